#include "peglab/stats/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace peglab {

std::pair<double, double> wilson_interval(int successes, int trials) {
  if (trials <= 0) return {0.0, 1.0};
  const double z = 1.96, n = trials, p = successes / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = static_cast<std::size_t>(std::ceil(pos));
  if (lo == hi || v[lo] == v[hi]) return v[lo];  // also keeps inf (a diverged run) from NaN
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

double half_success_magnitude(const std::vector<double>& magnitudes,
                              const std::vector<double>& rates) {
  for (std::size_t i = 0; i < rates.size(); ++i) {
    if (rates[i] <= 0.5) {
      if (i == 0) return rates[0] < 0.5 ? 0.0 : magnitudes[0];
      const double f = (rates[i - 1] - 0.5) / (rates[i - 1] - rates[i]);
      return magnitudes[i - 1] + f * (magnitudes[i] - magnitudes[i - 1]);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace peglab
