# peglab::study - the suite framework: the Study interface a suite's parts implement
# (studies/ holds the built-in ones), the results store with its declared tables, the
# runner (threads, shards, merge, MPI coordinator and workers), the report's skeleton and
# the figure driver. It names no study.
find_package(tomlplusplus REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)
find_package(SQLite3 REQUIRED)

add_library(peglab_study SHARED
  src/study.cpp src/store.cpp src/suite_file.cpp src/runner.cpp src/merge.cpp src/finish.cpp
  src/report.cpp src/distributed_suite.cpp)
add_library(peglab::study ALIAS peglab_study)
target_link_libraries(peglab_study
  PUBLIC peglab::experiments peglab::plugin
  PRIVATE peglab::stats fmt::fmt tomlplusplus::tomlplusplus TBB::tbb SQLite::SQLite3)
# the figure driver and the shared conventions of every study's figure module: share/
# peglab/figures in an installed peglab (found beside the executable), else this tree's
set(PEGLAB_INSTALLED_FIGURES_DIR ${CMAKE_INSTALL_DATADIR}/peglab/figures CACHE INTERNAL "")
target_compile_definitions(peglab_study PRIVATE
  PEGLAB_SOURCE_FIGURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/figures"
  PEGLAB_INSTALLED_FIGURES_DIR="${PEGLAB_INSTALLED_FIGURES_DIR}"
  PEGLAB_VERSION="${PROJECT_VERSION}")
peglab_library(peglab_study study)
install(FILES figures/plot_suite.py figures/peglab_plots.py
        DESTINATION ${PEGLAB_INSTALLED_FIGURES_DIR})
