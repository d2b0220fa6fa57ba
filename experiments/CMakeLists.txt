# peglab::experiments - what an experiment is made of, below the suite layer: experiment
# files (TOML, every key checked with its line) and the one --set grammar, learning
# problems and the learning loop, the physics-step refinement analysis, disturbances as
# files describe them, the rollout player, and child processes without a shell.
find_package(tomlplusplus REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)

add_library(peglab_experiments SHARED
  src/settings.cpp src/experiment_file.cpp src/learning.cpp src/refine.cpp src/process.cpp
  src/plugins.cpp src/disturbances.cpp src/player.cpp)
add_library(peglab::experiments ALIAS peglab_experiments)
target_link_libraries(peglab_experiments
  PUBLIC peglab::core peglab::policies peglab::learners peglab::plugin
  PRIVATE peglab::stats fmt::fmt tomlplusplus::tomlplusplus TBB::tbb)
peglab_library(peglab_experiments experiments)
