#pragma once
// Comparisons that decide claims: each gives one-sided p-values for and against "a is
// better than b", the test it used, and the sample per group that would decide it at the
// observed effect (docs/statistics.md states which test each claim uses, and why).
//
// A learner that repeats one run for every seed (FD is noise-free) is not a sample: its
// outcome is a constant, and a comparison with it is a one-sample sign test of the other
// learner's runs against that constant; two such learners are compared as numbers.

#include <string>
#include <vector>

#include "peglab/stats/survival.hpp"
#include "peglab/stats/tests.hpp"

namespace peglab {

struct Comparison {
  double p_for = 1, p_against = 1;
  std::string test;  ///< the test, in a few words
  /// Runs per group for power 0.8 at the comparison's `alpha` (give the level each test
  /// gets after the family's adjustment, e.g. 0.05 / tests) to decide the direction the
  /// data lean to, at the observed effect; 0 when no effect was observed (no sample decides
  /// it), -1 when not computable.
  int needed = -1;
};

/// The exact binomial test of k successes in n trials against rate p0 (`greater`: the
/// rate is above p0); p = 1 for n = 0.
double binomial_test_p(int successes, int trials, double p0, Alternative alternative);

/// Trials for the one-sided exact binomial test at alpha to tell rate q from p0 with
/// `power` (exact: the first n whose rejection region has that probability under q; the
/// test's power is a sawtooth in n); 0 when q == p0, -1 beyond 100000.
int seeds_for_one_rate(double q, double p0, double alpha = 0.05, double power = 0.8);

/// Rollouts to success, a sooner than b: the one-sided log-rank test of the censored times;
/// the sign test against a constant when one side repeats one run.
Comparison compare_times(const std::vector<SurvivalObservation>& a, bool a_repeats,
                         const std::vector<SurvivalObservation>& b, bool b_repeats,
                         double alpha = 0.05);

/// Values (costs), a lower than b: the one-sided Mann-Whitney U test; the sign test against
/// a constant when one side repeats one run.
Comparison compare_values(const std::vector<double>& a, bool a_repeats,
                          const std::vector<double>& b, bool b_repeats, double alpha = 0.05);

/// Success rates, k1/n1 higher than k2/n2: the one-sided Fisher exact test.
Comparison compare_rates(int k1, int n1, int k2, int n2, double alpha = 0.05);

/// A success rate higher than p0: the one-sided exact binomial test.
Comparison compare_rate_to(int successes, int trials, double p0, double alpha = 0.05);

/// The comparison with its direction reversed ("a is worse than b").
Comparison reversed(Comparison c);

/// Every part holds (an intersection-union test): for, the largest p; against, any part
/// reversed (Bonferroni over the parts). Sample needed: the largest over the parts when
/// all lean for the claim, else the smallest over the parts that lean against it.
Comparison all_of(const std::vector<Comparison>& parts, const std::string& test);

/// Some part holds (a union): for, the smallest p times the parts (Bonferroni); against,
/// the same for the reversed parts. Sample needed: the smallest over the parts.
Comparison some_of(const std::vector<Comparison>& parts, const std::string& test);

}  // namespace peglab
