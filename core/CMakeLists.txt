# peglab::core - the engine-free vocabulary: world interface, parameters, registries,
# random streams and the rollout runner. It must never include an engine header.
add_library(peglab_core SHARED
  src/disturbance.cpp
  src/errors.cpp
  src/params.cpp
  src/random.cpp
  src/rollout.cpp
  src/sample.cpp
  src/task.cpp
  src/world.cpp)
add_library(peglab::core ALIAS peglab_core)
target_link_libraries(peglab_core PUBLIC Eigen3::Eigen PRIVATE fmt::fmt)
peglab_library(peglab_core core)

# peglab/core/version.hpp, generated, beside the headers in the build tree and the prefix
set(_peglab_generated ${PROJECT_BINARY_DIR}/generated/include)
configure_file(version.hpp.in ${_peglab_generated}/peglab/core/version.hpp @ONLY)
target_include_directories(peglab_core PUBLIC $<BUILD_INTERFACE:${_peglab_generated}>)
install(FILES ${_peglab_generated}/peglab/core/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/peglab/core)
