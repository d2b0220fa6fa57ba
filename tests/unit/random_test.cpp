#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "peglab/core/random.hpp"

namespace peglab {

TEST_CASE("random_stream_depends_only_on_its_key") {
  RandomStream a(StreamKey{7, 1, 2, 3});
  RandomStream b(StreamKey{7, 1, 2, 3});
  for (int i = 0; i < 100; ++i) CHECK(a.next_u64() == b.next_u64());
}

TEST_CASE("random_streams_with_different_keys_differ") {
  const StreamKey keys[] = {{7, 1, 2, 3}, {8, 1, 2, 3}, {7, 2, 2, 3},
                            {7, 1, 3, 3}, {7, 1, 2, 4}, {7, 3, 2, 1}};
  for (std::size_t i = 0; i < std::size(keys); ++i) {
    for (std::size_t j = i + 1; j < std::size(keys); ++j) {
      RandomStream a(keys[i]);
      RandomStream b(keys[j]);
      CHECK(a.next_u64() != b.next_u64());
    }
  }
}

TEST_CASE("random_normal_has_zero_mean_and_unit_variance") {
  RandomStream r(StreamKey{1, 0, 0, 0});
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / n;
  const double var = sum_sq / n - mean * mean;
  // 5 standard errors: sd(mean) = 1/sqrt(n), sd(var) = sqrt(2/n)
  CHECK(std::abs(mean) < 5.0 / std::sqrt(n));
  CHECK(std::abs(var - 1.0) < 5.0 * std::sqrt(2.0 / n));
}

TEST_CASE("random_uniform_is_in_the_unit_interval") {
  RandomStream r(StreamKey{2, 0, 0, 0});
  double lo = 1.0, hi = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const double u = r.uniform();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  CHECK(lo >= 0.0);
  CHECK(hi < 1.0);
  CHECK(lo < 0.01);
  CHECK(hi > 0.99);
}

}  // namespace peglab
