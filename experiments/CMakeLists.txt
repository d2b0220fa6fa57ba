# peglab::experiments - the command implementations behind the `peglab` executable.
find_package(CLI11 REQUIRED CONFIG)

find_package(tomlplusplus REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)
find_package(SQLite3 REQUIRED)

add_library(peglab_experiments
  src/catalog.cpp src/settings.cpp src/experiment_file.cpp src/learning.cpp src/learn.cpp
  src/store.cpp src/report.cpp src/suite.cpp src/refine.cpp src/process.cpp src/commands.cpp)
add_library(peglab::experiments ALIAS peglab_experiments)
target_include_directories(peglab_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(peglab_experiments
  PUBLIC peglab::core peglab::policies peglab::learners
  PRIVATE peglab::backends peglab::task_peg_insertion peglab::task_push_box fmt::fmt
          CLI11::CLI11 tomlplusplus::tomlplusplus TBB::tbb SQLite::SQLite3)
target_compile_definitions(peglab_experiments PRIVATE
  PEGLAB_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plots/plot_suite.py"
  PEGLAB_VERSION="${PROJECT_VERSION}")
peglab_configure_target(peglab_experiments)

add_executable(peglab src/main.cpp)
target_link_libraries(peglab PRIVATE peglab::experiments)
peglab_configure_target(peglab)
