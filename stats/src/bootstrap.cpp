#include "peglab/stats/bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "checks.hpp"
#include "peglab/core/random.hpp"
#include "peglab/stats/stats.hpp"

namespace peglab {
namespace {

using detail::require;

// An index in [0, n) from one uniform draw (n > 0); the clamp guards the rounding of u * n.
std::size_t draw_index(RandomStream& stream, std::size_t n) {
  const auto i = static_cast<std::size_t>(stream.uniform() * static_cast<double>(n));
  return std::min(i, n - 1);
}

// One resample: every stratum drawn with replacement to its own size into `out` (already
// sized like `strata`, so no allocation per resample).
void resample(const std::vector<std::vector<double>>& strata, RandomStream& stream,
              std::vector<std::vector<double>>& out) {
  for (std::size_t s = 0; s < strata.size(); ++s) {
    for (double& value : out[s]) value = strata[s][draw_index(stream, strata[s].size())];
  }
}

}  // namespace

double interquartile_mean(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  for (double v : values) require(!std::isnan(v), "interquartile_mean: a value is NaN");
  std::sort(values.begin(), values.end());
  // scipy.stats.trim_mean(x, 0.25): floor(n / 4) dropped from each end
  const std::size_t cut = values.size() / 4;
  double sum = 0;
  for (std::size_t i = cut; i < values.size() - cut; ++i) sum += values[i];
  return sum / static_cast<double>(values.size() - 2 * cut);
}

BootstrapInterval stratified_bootstrap(const std::vector<std::vector<double>>& strata,
                                       const StrataStatistic& statistic, int resamples,
                                       std::uint64_t seed, double level) {
  require(static_cast<bool>(statistic), "stratified_bootstrap: no statistic");
  require(resamples >= 1, "stratified_bootstrap: resamples must be at least 1");
  require(detail::open_unit(level), "stratified_bootstrap: level must be in (0, 1)");
  BootstrapInterval result;
  result.estimate = statistic(strata);
  require(!std::isnan(result.estimate), "stratified_bootstrap: the statistic of the data is NaN");
  std::vector<std::vector<double>> sample;
  for (const auto& stratum : strata) sample.emplace_back(stratum.size());
  std::vector<double> values(static_cast<std::size_t>(resamples));
  for (std::size_t r = 0; r < values.size(); ++r) {
    // one stream per resample (the key's run): the same draws in whatever order they are made
    RandomStream stream(StreamKey{seed, r, 0, 0});
    resample(strata, stream, sample);
    values[r] = statistic(sample);
    require(!std::isnan(values[r]), "stratified_bootstrap: the statistic of a resample is NaN");
  }
  const double tail = (1 - level) / 2;
  result.low = quantile(values, tail);
  result.high = quantile(values, 1 - tail);
  return result;
}

double pooled_interquartile_mean(const std::vector<std::vector<double>>& strata) {
  std::vector<double> pooled;
  for (const auto& stratum : strata) pooled.insert(pooled.end(), stratum.begin(), stratum.end());
  return interquartile_mean(std::move(pooled));
}

}  // namespace peglab
