# peglab::stats - the statistics of reports and CSV summaries, in one place (the figure
# scripts read its results from the CSVs): Wilson and Clopper-Pearson intervals, quantiles,
# the hypothesis tests that decide claims (Fisher, Mann-Whitney, Holm) with their sample-size
# formulas, Kaplan-Meier and log-rank for censored times to success, and stratified bootstrap
# intervals of the interquartile mean. Distributions come from Boost.Math (header-only).
find_package(Boost 1.74 REQUIRED)

add_library(peglab_stats SHARED src/stats.cpp src/tests.cpp src/survival.cpp src/bootstrap.cpp
  src/compare.cpp)
add_library(peglab::stats ALIAS peglab_stats)
# both private: the public headers name neither Boost nor core's types (the bootstrap's
# RandomStream is used in the .cpp only)
target_link_libraries(peglab_stats PRIVATE peglab::core Boost::headers)
peglab_library(peglab_stats stats)
