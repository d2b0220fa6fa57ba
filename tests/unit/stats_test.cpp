// The statistics of reports and CSV summaries (stats/): known answers.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "peglab/stats/stats.hpp"

using namespace peglab;

TEST_CASE("wilson_interval_known_answers") {
  // (k, n) = (10, 20): centre 0.5, half-width 1.96 sqrt(0.25/20 + 1.96^2/1600) / (1 + 1.96^2/20)
  const auto [lo, hi] = wilson_interval(10, 20);
  const double z2 = 1.96 * 1.96;
  const double half = 1.96 * std::sqrt(0.25 / 20 + z2 / 1600) / (1 + z2 / 20);
  CHECK(lo == doctest::Approx(0.5 - half).epsilon(1e-12));
  CHECK(hi == doctest::Approx(0.5 + half).epsilon(1e-12));
  CHECK(lo == doctest::Approx(0.2993).epsilon(1e-3));
  // none of 20: [0, z^2 / (n + z^2)]
  const auto [lo0, hi0] = wilson_interval(0, 20);
  CHECK(lo0 == 0.0);
  CHECK(hi0 == doctest::Approx(z2 / (20 + z2)).epsilon(1e-12));
  const auto [lo20, hi20] = wilson_interval(20, 20);
  CHECK(hi20 == 1.0);
  CHECK(lo20 == doctest::Approx(20 / (20 + z2)).epsilon(1e-12));
}

TEST_CASE("half_success_magnitude_interpolates_where_the_rate_falls_to_one_half") {
  const std::vector<double> m = {0.0, 1.0, 2.0, 4.0};
  CHECK(half_success_magnitude(m, {1.0, 0.9, 0.3, 0.0}) == doctest::Approx(1.0 + 0.4 / 0.6));
  CHECK(std::isnan(half_success_magnitude(m, {1.0, 1.0, 0.8, 0.6})));
  CHECK(half_success_magnitude(m, {0.4, 0.2, 0.0, 0.0}) == 0.0);
  CHECK(half_success_magnitude(m, {1.0, 0.5, 0.0, 0.0}) == 1.0);
}

TEST_CASE("quantile_interpolates_linearly_between_order_statistics_as_numpy") {
  // numpy.percentile([4, 1, 3, 2], [25, 50, 75]) = 1.75, 2.5, 3.25
  const std::vector<double> v = {4.0, 1.0, 3.0, 2.0};
  CHECK(quantile(v, 0.25) == doctest::Approx(1.75));
  CHECK(quantile(v, 0.5) == doctest::Approx(2.5));
  CHECK(quantile(v, 0.75) == doctest::Approx(3.25));
  CHECK(quantile({7.0}, 0.9) == 7.0);
  // a diverged run's infinite cost stays infinite, never NaN
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(quantile({1.0, inf, inf}, 0.75) == inf);
}
