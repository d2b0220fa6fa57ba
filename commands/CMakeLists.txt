# peglab::commands - the `peglab` command line as a library: one file per command
# (src/<command>.cpp: its options and what it runs), run_cli a table of them. cli/ is the
# executable around it; a program of one's own calls run_cli with its own Catalog.
find_package(CLI11 REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)

add_library(peglab_commands SHARED
  src/cli.cpp src/list.cpp src/episode.cpp src/rollout.cpp src/compare.cpp src/render.cpp
  src/refine.cpp src/check_task.cpp src/robustness.cpp src/learn.cpp src/suite.cpp)
add_library(peglab::commands ALIAS peglab_commands)
target_link_libraries(peglab_commands
  PUBLIC peglab::plugin peglab::experiments
  PRIVATE peglab::study peglab::stats fmt::fmt CLI11::CLI11 TBB::tbb)
target_compile_definitions(peglab_commands PRIVATE
  PEGLAB_GIF_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/render_gif.py"
  PEGLAB_INSTALLED_GIF_SCRIPT="${CMAKE_INSTALL_DATADIR}/peglab/render_gif.py")
peglab_library(peglab_commands commands)
install(FILES render_gif.py DESTINATION ${CMAKE_INSTALL_DATADIR}/peglab)
