# peglab::stats - the statistics of reports and CSV summaries (intervals, quantiles), in
# one place: the figure scripts read its results from the CSVs.
add_library(peglab_stats SHARED src/stats.cpp)
add_library(peglab::stats ALIAS peglab_stats)
peglab_library(peglab_stats stats)
