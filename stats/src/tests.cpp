#include "peglab/stats/tests.hpp"

#include <algorithm>
#include <boost/math/distributions/hypergeometric.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "checks.hpp"

namespace peglab {
namespace {

using detail::require;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Splits beyond which the Mann-Whitney test switches to the normal approximation.
constexpr double kMaxExactSplits = 200000;
// Fisher's two-sided test counts a table "no more likely" within this relative error, so
// that tables of equal probability are not split by rounding (R's fisher.test uses 1e-7).
constexpr double kFisherRelativeTolerance = 1e-7;

// The pooled sample's mid-ranks, doubled so that they are integers (sums compare exactly),
// and the tie term sum(t^3 - t) over the groups of t equal values.
struct PooledRanks {
  std::vector<std::int64_t> doubled;  // in the order given: a's values, then b's
  double tie_term = 0;
};

PooledRanks pooled_ranks(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> values(a);
  values.insert(values.end(), b.begin(), b.end());
  for (double v : values) require(!std::isnan(v), "mann_whitney_p: a value is NaN");
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return values[i] < values[j]; });
  PooledRanks ranks{std::vector<std::int64_t>(values.size()), 0.0};
  for (std::size_t first = 0; first < order.size();) {
    std::size_t end = first;
    while (end < order.size() && values[order[end]] == values[order[first]]) ++end;
    // 1-based positions first+1 .. end share the mid-rank (first + 1 + end) / 2
    const auto doubled = static_cast<std::int64_t>(first + 1 + end);
    for (std::size_t i = first; i < end; ++i) ranks.doubled[order[i]] = doubled;
    const auto t = static_cast<double>(end - first);
    ranks.tie_term += t * t * t - t;
    first = end;
  }
  return ranks;
}

// C(n, k), or anything above `limit` once it exceeds it (so it never overflows).
double bounded_binomial(std::size_t n, std::size_t k, double limit) {
  k = std::min(k, n - k);
  double c = 1;
  for (std::size_t i = 1; i <= k; ++i) {
    c = std::round(c * static_cast<double>(n - k + i) / static_cast<double>(i));
    if (c > limit) return c;
  }
  return c;
}

std::int64_t sum_of_first(const std::vector<std::int64_t>& ranks, std::size_t count) {
  return std::accumulate(ranks.begin(), ranks.begin() + static_cast<std::ptrdiff_t>(count),
                         std::int64_t{0});
}

// How many splits of the pooled ranks into groups of a's and b's sizes give a a doubled
// rank sum at most / at least the observed one, out of how many.
struct SplitCounts {
  double at_most = 0, at_least = 0, total = 0;
};

// Every split enumerated: the smaller group's positions run through all k-subsets in
// lexicographic order, with the chosen sum updated as positions move.
SplitCounts count_splits(const std::vector<std::int64_t>& ranks, std::size_t a_size) {
  const std::size_t n = ranks.size();
  const bool choose_a = a_size <= n - a_size;
  const std::size_t k = choose_a ? a_size : n - a_size;
  const std::int64_t all = sum_of_first(ranks, n), observed = sum_of_first(ranks, a_size);
  std::vector<std::size_t> chosen(k);
  std::iota(chosen.begin(), chosen.end(), std::size_t{0});
  std::int64_t sum = sum_of_first(ranks, k);
  SplitCounts counts;
  for (;;) {
    const std::int64_t a_sum = choose_a ? sum : all - sum;
    counts.at_most += a_sum <= observed ? 1 : 0;
    counts.at_least += a_sum >= observed ? 1 : 0;
    counts.total += 1;
    std::size_t i = k;  // the last position that can still move right
    while (i > 0 && chosen[i - 1] == n - k + (i - 1)) --i;
    if (i == 0) break;
    for (std::size_t j = i - 1; j < k; ++j) {
      sum -= ranks[chosen[j]];
      chosen[j] = j == i - 1 ? chosen[j] + 1 : chosen[j - 1] + 1;
      sum += ranks[chosen[j]];
    }
  }
  return counts;
}

// Whether the table with x first-group successes (probability px) counts toward the p-value
// of the observed k1 (probability `observed`).
bool as_extreme(int x, double px, int k1, double observed, Alternative alternative) {
  switch (alternative) {
    case Alternative::less:
      return x <= k1;
    case Alternative::greater:
      return x >= k1;
    case Alternative::two_sided:
      break;
  }
  return px <= observed * (1 + kFisherRelativeTolerance);
}

double one_or_two_sided(double p_less, double p_greater, Alternative alternative) {
  switch (alternative) {
    case Alternative::less:
      return std::min(1.0, p_less);
    case Alternative::greater:
      return std::min(1.0, p_greater);
    case Alternative::two_sided:
      break;
  }
  return std::min(1.0, 2 * std::min(p_less, p_greater));
}

// scipy's "asymptotic" p-value: U against its null normal with the tie-corrected variance,
// each tail's statistic moved half a unit toward the mean (continuity).
double mann_whitney_normal_p(const PooledRanks& ranks, std::size_t a_size,
                             Alternative alternative) {
  const auto na = static_cast<double>(a_size);
  const auto n = static_cast<double>(ranks.doubled.size());
  const double nb = n - na;
  const double u_a =
      static_cast<double>(sum_of_first(ranks.doubled, a_size)) / 2 - na * (na + 1) / 2;
  const double variance = na * nb / 12 * ((n + 1) - ranks.tie_term / (n * (n - 1)));
  if (variance <= 0) return 1.0;  // every value tied: no order to test
  const boost::math::normal_distribution<double> normal;
  const auto upper_tail = [&](double u) {
    return boost::math::cdf(
        boost::math::complement(normal, (u - na * nb / 2 - 0.5) / std::sqrt(variance)));
  };
  // P(U_a <= u) is P(U_b >= na nb - u): the null distribution is symmetric
  return one_or_two_sided(upper_tail(na * nb - u_a), upper_tail(u_a), alternative);
}

}  // namespace

std::pair<double, double> clopper_pearson_interval(int successes, int trials, double level) {
  require(detail::open_unit(level), "clopper_pearson_interval: level must be in (0, 1)");
  require(trials >= 0 && successes >= 0 && successes <= trials,
          "clopper_pearson_interval: successes must be in [0, trials]");
  if (trials == 0) return {0.0, 1.0};
  const double k = successes, n = trials, tail = (1 - level) / 2;
  const double low = successes == 0 ? 0.0 : boost::math::ibeta_inv(k, n - k + 1, tail);
  const double high = successes == trials ? 1.0 : boost::math::ibeta_inv(k + 1, n - k, 1 - tail);
  return {low, high};
}

double fisher_exact_p(int k1, int n1, int k2, int n2, Alternative alternative) {
  require(n1 >= 0 && n2 >= 0 && k1 >= 0 && k2 >= 0 && k1 <= n1 && k2 <= n2,
          "fisher_exact_p: successes must be in [0, trials]");
  const int total = n1 + n2, successes = k1 + k2;
  // an empty row or column leaves one possible table (scipy: p = 1)
  if (n1 == 0 || n2 == 0 || successes == 0 || successes == total) return 1.0;
  // k1 given the margins: n1 draws from `total` runs of which `successes` succeeded
  const boost::math::hypergeometric_distribution<double> table(
      static_cast<unsigned>(successes), static_cast<unsigned>(n1), static_cast<unsigned>(total));
  const double observed = boost::math::pdf(table, static_cast<unsigned>(k1));
  double p = 0;
  for (int x = std::max(0, n1 + successes - total); x <= std::min(n1, successes); ++x) {
    const double px = boost::math::pdf(table, static_cast<unsigned>(x));
    if (as_extreme(x, px, k1, observed, alternative)) p += px;
  }
  return std::min(1.0, p);
}

double mann_whitney_p(const std::vector<double>& a, const std::vector<double>& b,
                      Alternative alternative) {
  const PooledRanks ranks = pooled_ranks(a, b);  // checks for NaN even when a sample is empty
  if (a.empty() || b.empty()) return 1.0;
  if (bounded_binomial(ranks.doubled.size(), a.size(), kMaxExactSplits) > kMaxExactSplits) {
    return mann_whitney_normal_p(ranks, a.size(), alternative);
  }
  const SplitCounts counts = count_splits(ranks.doubled, a.size());
  // a small rank sum means a tends to be smaller: `less` is the lower tail
  return one_or_two_sided(counts.at_most / counts.total, counts.at_least / counts.total,
                          alternative);
}

double probability_of_improvement(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) return 0.5;
  double wins = 0;
  for (double x : a) {
    require(!std::isnan(x), "probability_of_improvement: a value is NaN");
    for (double y : b) {
      require(!std::isnan(y), "probability_of_improvement: a value is NaN");
      wins += x < y ? 1.0 : x == y ? 0.5 : 0.0;
    }
  }
  return wins / (static_cast<double>(a.size()) * static_cast<double>(b.size()));
}

std::vector<double> holm_adjust(const std::vector<double>& p_values) {
  for (double p : p_values) require(p >= 0 && p <= 1, "holm_adjust: a p-value is not in [0, 1]");
  const std::size_t m = p_values.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return p_values[i] < p_values[j]; });
  // the r-th smallest is multiplied by (m - r); the running maximum keeps the order
  std::vector<double> adjusted(m);
  double running = 0;
  for (std::size_t r = 0; r < m; ++r) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - r) * p_values[order[r]]));
    adjusted[order[r]] = running;
  }
  return adjusted;
}

int seeds_for_two_rates(double p1, double p2, double alpha, double power) {
  require(p1 >= 0 && p1 <= 1 && p2 >= 0 && p2 <= 1, "seeds_for_two_rates: a rate is not in [0, 1]");
  const double z =
      detail::power_z_sum(alpha, power, "seeds_for_two_rates: need 0 < alpha < power < 1");
  if (p1 == p2) return 0;
  const double h = std::abs(2 * std::asin(std::sqrt(p1)) - 2 * std::asin(std::sqrt(p2)));
  // each group's arcsine has variance 1/n, so the difference has 2/n
  return detail::ceil_count(2 * (z / h) * (z / h));
}

int seeds_for_rank_test(double prob, double alpha, double power) {
  require(prob >= 0 && prob <= 1, "seeds_for_rank_test: prob is not in [0, 1]");
  const double z =
      detail::power_z_sum(alpha, power, "seeds_for_rank_test: need 0 < alpha < power < 1");
  if (prob == 0.5) return 0;
  // Noether: N = z^2 / (12 c (1 - c) (prob - 1/2)^2) in total; c = 1/2, halved per group
  const double effect = prob - 0.5;
  return detail::ceil_count(z * z / (6 * effect * effect));
}

double normal_quantile(double p) {
  require(p >= 0 && p <= 1, "normal_quantile: p is not in [0, 1]");
  if (p == 0) return -kInfinity;
  if (p == 1) return kInfinity;
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}

}  // namespace peglab
