# peglab::core - the engine-free vocabulary: world interface, parameters, registries,
# random streams and the rollout runner. It must never include an engine header.
add_library(peglab_core
  src/params.cpp
  src/random.cpp
  src/rollout.cpp
  src/world.cpp)
add_library(peglab::core ALIAS peglab_core)
target_include_directories(peglab_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(peglab_core PUBLIC Eigen3::Eigen PRIVATE fmt::fmt)
peglab_configure_target(peglab_core)
