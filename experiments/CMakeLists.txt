# peglab::experiments - the commands behind the `peglab` executable (cli/), callable as a
# library: experiment and suite files, learning runs, the results store, reports.
find_package(CLI11 REQUIRED CONFIG)

find_package(tomlplusplus REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)
find_package(SQLite3 REQUIRED)

add_library(peglab_experiments SHARED
  src/catalog.cpp src/settings.cpp src/experiment_file.cpp src/learning.cpp src/learn.cpp
  src/store.cpp src/report.cpp src/suite.cpp src/refine.cpp src/process.cpp src/plugins.cpp
  src/check_task.cpp src/robustness.cpp src/render.cpp src/commands.cpp
  src/distributed_suite.cpp)
add_library(peglab::experiments ALIAS peglab_experiments)
target_link_libraries(peglab_experiments
  PUBLIC peglab::core peglab::policies peglab::learners peglab::plugin
  PRIVATE peglab::backends peglab::task_peg_insertion peglab::task_push_box fmt::fmt
          CLI11::CLI11 tomlplusplus::tomlplusplus TBB::tbb SQLite::SQLite3)
# the figure script: share/peglab in an installed peglab (found beside the executable),
# else this source tree's
target_compile_definitions(peglab_experiments PRIVATE
  PEGLAB_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plots/plot_suite.py"
  PEGLAB_INSTALLED_PLOT_SCRIPT="${CMAKE_INSTALL_DATADIR}/peglab/plot_suite.py"
  PEGLAB_GIF_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plots/render_gif.py"
  PEGLAB_INSTALLED_GIF_SCRIPT="${CMAKE_INSTALL_DATADIR}/peglab/render_gif.py"
  PEGLAB_VERSION="${PROJECT_VERSION}")
peglab_library(peglab_experiments experiments)
install(FILES plots/plot_suite.py plots/render_gif.py DESTINATION ${CMAKE_INSTALL_DATADIR}/peglab)
