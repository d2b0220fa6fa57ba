#pragma once
// Hypothesis tests and intervals for the report's verdicts (docs/statistics.md: which test
// decides which claim, and why). Distributions and quantiles come from Boost.Math; every
// function has known-answer tests against scipy (tests/unit/statistics_test.cpp). An argument
// out of range (a count outside [0, n], a level or probability outside its interval, NaN
// data, alpha >= power) throws std::invalid_argument: it is the caller's mistake, and a NaN
// let through would only surface later as a silent "inconclusive".

#include <cstdint>
#include <utility>
#include <vector>

namespace peglab {

/// The direction of a one-sided test, or both.
enum class Alternative { two_sided, greater, less };

/// Clopper-Pearson (exact) interval for k successes in n trials at `level`: {low, high};
/// {0, 1} for n = 0.
std::pair<double, double> clopper_pearson_interval(int successes, int trials, double level = 0.95);

/// Fisher's exact test on the 2x2 table (k1 of n1 against k2 of n2). `greater`: the
/// alternative that the first rate is higher (scipy.stats.fisher_exact's convention on
/// [[k1, n1-k1], [k2, n2-k2]]); two-sided sums the tables no more likely than the observed
/// (within a relative 1e-7, as R's fisher.test, so that equally likely tables are not split
/// by rounding). 1 when a margin is empty (only one table is possible).
double fisher_exact_p(int k1, int n1, int k2, int n2, Alternative alternative);

/// The Mann-Whitney U test of samples a and b. `less`: the alternative that a tends to be
/// smaller than b. Exact (the permutation distribution of the rank sum with mid-ranks for
/// ties, every split enumerated) while C(n_a + n_b, n_a) <= 200000; beyond that, the normal
/// approximation with the tie correction and a continuity correction (scipy's "asymptotic").
/// Infinite values are ranked (a diverged run's infinite cost is the largest); NaN is not
/// allowed. p = 1 when either sample is empty.
double mann_whitney_p(const std::vector<double>& a, const std::vector<double>& b,
                      Alternative alternative);

/// P(X < Y) + P(X = Y) / 2 for X drawn from a and Y from b (the probability that a run
/// from a has the lower value: with costs, that a improves on b); 0.5 if either is empty.
double probability_of_improvement(const std::vector<double>& a, const std::vector<double>& b);

/// Holm's step-down adjustment of a family of p-values (same order as given; each adjusted
/// value at most 1): reject hypothesis i at level alpha when adjusted[i] <= alpha.
std::vector<double> holm_adjust(const std::vector<double>& p_values);

/// Seeds per group for a one-sided test at `alpha` to detect success rates p1 against p2
/// with `power` (the arcsine normal approximation, Cohen's h: n = 2 ((z_alpha + z_power) /
/// h)^2, rounded up); 0 when p1 == p2 (no effect to detect: never decided). Saturates at
/// INT_MAX.
int seeds_for_two_rates(double p1, double p2, double alpha = 0.05, double power = 0.8);

/// Seeds per group for a one-sided Mann-Whitney test at `alpha` with `power` when the
/// probability of improvement is `prob` (Noether's formula with equal groups: n =
/// (z_alpha + z_power)^2 / (6 (prob - 1/2)^2), rounded up); 0 when prob == 0.5.
int seeds_for_rank_test(double prob, double alpha = 0.05, double power = 0.8);

/// The standard normal quantile (Boost.Math), for power formulas; -inf at 0, +inf at 1.
double normal_quantile(double p);

}  // namespace peglab
