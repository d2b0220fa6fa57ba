#pragma once
// Aggregate scores over seeds and engines with stratified bootstrap intervals, as
// Agarwal et al. (2021, rliable) recommend for few seeds: resample runs within each
// stratum (an engine, a task), keep the strata, and take percentile intervals.

#include <cstdint>
#include <functional>
#include <vector>

namespace peglab {

/// The interquartile mean exactly as rliable's IQM, scipy.stats.trim_mean(x, 0.25): floor(n/4)
/// values dropped from each end of the sorted sample, the mean of the rest (no fractional
/// weights: for n = 1..3 the mean of all). NaN for an empty sample (the only NaN it returns
/// besides a middle that holds both infinities); a NaN value throws std::invalid_argument.
double interquartile_mean(std::vector<double> values);

/// A point estimate and its percentile interval.
struct BootstrapInterval {
  double estimate = 0, low = 0, high = 0;
};

/// A statistic of strata (each a sample of runs).
using StrataStatistic = std::function<double(const std::vector<std::vector<double>>&)>;

/// The stratified bootstrap: `resamples` times, every stratum resampled with replacement to
/// its own size from the stream seeded by `seed` (peglab's counter-based stream: the same
/// seed gives the same interval on any machine), and the statistic's percentile interval at
/// `level`. The estimate is the statistic of the data as given. Throws std::invalid_argument
/// for resamples < 1, a level outside (0, 1), or a statistic that is NaN for the data or a
/// resample (e.g. every stratum empty).
BootstrapInterval stratified_bootstrap(const std::vector<std::vector<double>>& strata,
                                       const StrataStatistic& statistic, int resamples,
                                       std::uint64_t seed, double level = 0.95);

/// The IQM of all strata pooled (rliable's aggregate).
double pooled_interquartile_mean(const std::vector<std::vector<double>>& strata);

}  // namespace peglab
