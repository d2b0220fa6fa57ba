# peglab::plugin - the Catalog (every registry of a program), the PEGLAB_PLUGIN macro a
# plugin is written with, and the loader that adds a plugin's entries at run time.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(peglab_plugin SHARED src/loader.cpp)
add_library(peglab::plugin ALIAS peglab_plugin)
target_link_libraries(peglab_plugin PUBLIC peglab::core peglab::policies peglab::learners
                                    PRIVATE fmt::fmt OpenSSL::Crypto ${CMAKE_DL_LIBS})
peglab_library(peglab_plugin plugin)
