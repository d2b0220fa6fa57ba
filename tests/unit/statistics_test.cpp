// The hypothesis tests, survival curves and bootstrap of stats/: known answers. Each
// expected number says how it was computed (scipy 1.10, /usr/bin/python3, `from scipy import
// stats`), so that it can be re-derived; "by hand" means the textbook formula in plain Python.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "peglab/stats/bootstrap.hpp"
#include "peglab/stats/compare.hpp"
#include "peglab/stats/survival.hpp"
#include "peglab/stats/tests.hpp"

using namespace peglab;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

doctest::Approx near(double value) { return doctest::Approx(value).epsilon(1e-10); }

// The p-values of the three alternatives, in the order less, greater, two-sided.
struct Ps {
  double less, greater, two_sided;
};

void check_mann_whitney(const std::vector<double>& a, const std::vector<double>& b, Ps p) {
  CHECK(mann_whitney_p(a, b, Alternative::less) == near(p.less));
  CHECK(mann_whitney_p(a, b, Alternative::greater) == near(p.greater));
  CHECK(mann_whitney_p(a, b, Alternative::two_sided) == near(p.two_sided));
}

void check_fisher(int k1, int n1, int k2, int n2, Ps p) {
  CHECK(fisher_exact_p(k1, n1, k2, n2, Alternative::less) == near(p.less));
  CHECK(fisher_exact_p(k1, n1, k2, n2, Alternative::greater) == near(p.greater));
  CHECK(fisher_exact_p(k1, n1, k2, n2, Alternative::two_sided) == near(p.two_sided));
}

std::vector<SurvivalObservation> observations(const std::vector<std::pair<double, bool>>& runs) {
  std::vector<SurvivalObservation> out;
  for (const auto& [time, event] : runs) out.push_back({time, event});
  return out;
}

}  // namespace

TEST_CASE("clopper_pearson_interval_matches_scipy_binomtest_exact") {
  // stats.binomtest(3, 10).proportion_ci(confidence_level=0.95, method="exact")
  auto [lo, hi] = clopper_pearson_interval(3, 10);
  CHECK(lo == near(0.06673951117773447));
  CHECK(hi == near(0.652452850060008));
  // stats.binomtest(0, 10).proportion_ci(method="exact"): low is 0 exactly
  std::tie(lo, hi) = clopper_pearson_interval(0, 10);
  CHECK(lo == 0.0);
  CHECK(hi == near(0.30849710781876294));
  // stats.binomtest(10, 10).proportion_ci(method="exact"): high is 1 exactly
  std::tie(lo, hi) = clopper_pearson_interval(10, 10);
  CHECK(lo == near(0.6915028921812371));
  CHECK(hi == 1.0);
  // stats.binomtest(7, 20).proportion_ci(confidence_level=0.9, method="exact")
  std::tie(lo, hi) = clopper_pearson_interval(7, 20, 0.9);
  CHECK(lo == near(0.17731091757446915));
  CHECK(hi == near(0.5580345113154889));
  CHECK(clopper_pearson_interval(0, 0) == std::pair{0.0, 1.0});
  CHECK_THROWS_AS(clopper_pearson_interval(11, 10), std::invalid_argument);
  CHECK_THROWS_AS(clopper_pearson_interval(1, 10, 1.0), std::invalid_argument);
}

TEST_CASE("fisher_exact_p_matches_scipy_in_every_direction") {
  // stats.fisher_exact([[k1, n1 - k1], [k2, n2 - k2]], alternative=a)[1] for a in
  // ("less", "greater", "two-sided")
  check_fisher(0, 10, 5, 10, {0.016253869969040248, 1.0, 0.032507739938080496});
  check_fisher(9, 10, 1, 10, {0.9999945874558878, 0.000546666955335686, 0.001093333910671372});
  check_fisher(17, 18, 13, 17, {0.9809384164222874, 0.1510263929618768, 0.17741935483870971});
  // equal rates: the two-sided test sums every table (both tails are equally likely)
  check_fisher(3, 10, 3, 10, {0.6857585139318886, 0.6857585139318885, 1.0});
  // an asymmetric table: no table in the other tail is as unlikely, two-sided == less
  check_fisher(2, 5, 8, 9, {0.0949050949050949, 0.995004995004995, 0.0949050949050949});
  // an empty margin leaves one table (scipy returns p = 1)
  check_fisher(0, 5, 0, 5, {1.0, 1.0, 1.0});
  check_fisher(3, 3, 0, 0, {1.0, 1.0, 1.0});
  CHECK_THROWS_AS(fisher_exact_p(4, 3, 0, 1, Alternative::less), std::invalid_argument);
}

TEST_CASE("mann_whitney_exact_without_ties_matches_scipy_exact") {
  // stats.mannwhitneyu(a, b, alternative=alt, method="exact").pvalue
  check_mann_whitney({1.2, 3.4, 0.5, 2.2, 5.1}, {4.4, 6.0, 3.9, 7.3, 2.8, 8.1},
                     {0.025974025974025976, 0.984848484848485, 0.05194805194805195});
  // 10 against 10: C(20, 10) = 184756 splits, still exact
  const std::vector<double> a = {0.31, 1.72, 2.05, 0.88, 3.14, 1.41, 2.72, 0.57, 1.09, 2.36};
  const std::vector<double> b = {1.95, 3.33, 2.58, 4.01, 1.23, 3.77, 2.91, 4.45, 3.02, 2.14};
  check_mann_whitney(a, b, {0.0057481218471930546, 0.9955346511074066, 0.011496243694386109});
  // the alternatives swap with the samples
  CHECK(mann_whitney_p(b, a, Alternative::greater) == near(0.0057481218471930546));
}

TEST_CASE("mann_whitney_exact_with_ties_matches_brute_force_enumeration") {
  // Brute force in Python: r = stats.rankdata(a + b); sums = [r[list(c)].sum() for c in
  // itertools.combinations(range(len(r)), len(a))]; less = mean(sums <= r[:len(a)].sum()),
  // greater = mean(sums >= ...), two-sided = min(1, 2 min(less, greater)).
  // (scipy's method="exact" ignores ties, so it is not the reference here.)
  check_mann_whitney({1, 2, 2, 3, 5}, {2, 3, 3, 4, 6, 6},
                     {0.08658008658008658, 0.9393939393939394, 0.17316017316017315});
  // a diverged run's infinite cost is ranked as the largest, tied with the other infinities
  check_mann_whitney({1, 2, kInf}, {3, kInf, kInf}, {0.2, 0.95, 0.4});
  // every value tied: every split has the same rank sum
  check_mann_whitney({4, 4, 4}, {4, 4, 4, 4}, {1.0, 1.0, 1.0});
}

TEST_CASE("mann_whitney_asymptotic_matches_scipy_asymptotic_with_continuity") {
  // C(31, 15) > 200000 splits: the normal approximation with tie and continuity corrections.
  // a = [(i * 7) % 11 for i in range(15)], b = [(i * 5) % 13 + 2 for i in range(16)];
  // stats.mannwhitneyu(a, b, alternative=alt, method="asymptotic", use_continuity=True)
  std::vector<double> a, b;
  for (int i = 0; i < 15; ++i) a.push_back((i * 7) % 11);
  for (int i = 0; i < 16; ++i) b.push_back((i * 5) % 13 + 2);
  check_mann_whitney(a, b, {0.031210510487204177, 0.9714756674326059, 0.06242102097440835});
}

TEST_CASE("mann_whitney_edge_cases") {
  CHECK(mann_whitney_p({}, {1.0, 2.0}, Alternative::less) == 1.0);
  CHECK(mann_whitney_p({1.0}, {}, Alternative::two_sided) == 1.0);
  // all 31 values tied in the asymptotic branch: zero variance, nothing to test
  CHECK(mann_whitney_p(std::vector<double>(15, 1.0), std::vector<double>(16, 1.0),
                       Alternative::less) == 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(mann_whitney_p({1.0, nan}, {2.0}, Alternative::less), std::invalid_argument);
}

TEST_CASE("probability_of_improvement_counts_pairs_with_ties_as_half") {
  // by hand: pairs (1,2) (1,3) (1,4) (2,3) (2,4) (3,4) below, (2,2) (3,3) tied: (6 + 1) / 9;
  // the same as 1 - U1 / 9 with U1 = stats.mannwhitneyu([1, 2, 3], [2, 3, 4]).statistic
  CHECK(probability_of_improvement({1, 2, 3}, {2, 3, 4}) == near(7.0 / 9.0));
  CHECK(probability_of_improvement({2, 3, 4}, {1, 2, 3}) == near(2.0 / 9.0));
  CHECK(probability_of_improvement({1, kInf}, {kInf}) == near(0.75));
  CHECK(probability_of_improvement({}, {1.0}) == 0.5);
}

TEST_CASE("holm_adjust_steps_down_and_keeps_the_order_given") {
  // by hand (statsmodels' multipletests(method="holm")): sorted 0.01 * 3, 0.03 * 2,
  // 0.04 * 1 -> 0.03, 0.06, max(0.06, 0.04); back in the given order
  std::vector<double> adjusted = holm_adjust({0.01, 0.04, 0.03});
  REQUIRE(adjusted.size() == 3);
  CHECK(adjusted[0] == near(0.03));
  CHECK(adjusted[1] == near(0.06));
  CHECK(adjusted[2] == near(0.06));
  // sorted 0.01 * 4, 0.02 * 3, 0.5 * 2 (capped at 1), 0.9 * 1 -> max with 1
  adjusted = holm_adjust({0.5, 0.01, 0.9, 0.02});
  REQUIRE(adjusted.size() == 4);
  CHECK(adjusted[0] == 1.0);
  CHECK(adjusted[1] == near(0.04));
  CHECK(adjusted[2] == 1.0);
  CHECK(adjusted[3] == near(0.06));
  CHECK(holm_adjust({0.2}) == std::vector<double>{0.2});
  CHECK(holm_adjust({}).empty());
  CHECK_THROWS_AS(holm_adjust({0.1, std::nan("")}), std::invalid_argument);
}

TEST_CASE("sample_size_formulas_match_their_closed_forms") {
  // za = stats.norm.ppf(0.95), zb = stats.norm.ppf(0.8)
  // two rates, Cohen's h: 2 ((za + zb) / |2 asin(sqrt 0.9) - 2 asin(sqrt 0.5)|)^2 = 14.38
  CHECK(seeds_for_two_rates(0.9, 0.5) == 15);
  CHECK(seeds_for_two_rates(0.5, 0.9) == 15);
  // alpha 0.01, power 0.9: 2 ((ppf(0.99) + ppf(0.9)) / h(0.3, 0.6))^2 = 69.31
  CHECK(seeds_for_two_rates(0.3, 0.6, 0.01, 0.9) == 70);
  CHECK(seeds_for_two_rates(0.4, 0.4) == 0);
  // Noether, per group: (za + zb)^2 / (6 (0.8 - 0.5)^2) = 11.45
  CHECK(seeds_for_rank_test(0.8) == 12);
  // (ppf(0.975) + ppf(0.9))^2 / (6 * 0.2^2) = 43.78
  CHECK(seeds_for_rank_test(0.3, 0.025, 0.9) == 44);
  CHECK(seeds_for_rank_test(0.5) == 0);
  // Schoenfeld: 4 (za + zb)^2 / log(2)^2 = 51.47, the same for the ratio 1/2
  CHECK(events_for_log_rank(2.0) == 52);
  CHECK(events_for_log_rank(0.5) == 52);
  // 4 (ppf(0.975) + ppf(0.9))^2 / log(1.5)^2 = 255.65
  CHECK(events_for_log_rank(1.5, 0.025, 0.9) == 256);
  CHECK(events_for_log_rank(1.0) == 0);
  // stats.norm.ppf(0.975), stats.norm.ppf(0.1)
  CHECK(normal_quantile(0.975) == near(1.959963984540054));
  CHECK(normal_quantile(0.1) == near(-1.2815515655446004));
  CHECK(normal_quantile(1.0) == kInf);
  CHECK_THROWS_AS(normal_quantile(1.5), std::invalid_argument);
  CHECK_THROWS_AS(seeds_for_two_rates(0.9, 0.5, 0.05, 0.05), std::invalid_argument);
  CHECK_THROWS_AS(events_for_log_rank(0.0), std::invalid_argument);
}

TEST_CASE("kaplan_meier_with_censoring_matches_greenwood_log_log_by_hand") {
  // By hand in Python, at each event time t: n = runs with time >= t, d = events at t,
  // S *= 1 - d / n, g += d / (n (n - d)); var log(-log S) = g / log(S)^2, sigma = sqrt(var),
  // z = stats.norm.ppf(0.975); low = S ** exp(z sigma), high = S ** exp(-z sigma)
  // (lifelines' and R's conf.type = "log-log" band). The run censored at 3 is at risk at 3.
  const auto runs = observations({{2, true},
                                  {3, false},
                                  {3, true},
                                  {5, true},
                                  {5, true},
                                  {6, false},
                                  {8, true},
                                  {9, false},
                                  {11, true},
                                  {12, false}});
  const std::vector<SurvivalStep> steps = kaplan_meier(runs);
  struct Expected {
    double time;
    int at_risk, events;
    double survival, low, high;
  };
  const std::vector<Expected> expected = {
      {2, 10, 1, 0.9, 0.47300927136205034, 0.9852813933673431},
      {3, 9, 1, 0.8, 0.4086907816334043, 0.9458726458389117},
      {5, 7, 2, 0.5714285714285714, 0.21719270238228391, 0.8145721379207794},
      {8, 4, 1, 0.42857142857142855, 0.11404177765577755, 0.7184534248763591},
      {11, 2, 1, 0.21428571428571427, 0.012916601156909258, 0.5794907112498608}};
  REQUIRE(steps.size() == expected.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    CAPTURE(i);
    CHECK(steps[i].time == expected[i].time);
    CHECK(steps[i].at_risk == expected[i].at_risk);
    CHECK(steps[i].events == expected[i].events);
    CHECK(steps[i].survival == near(expected[i].survival));
    CHECK(steps[i].low == near(expected[i].low));
    CHECK(steps[i].high == near(expected[i].high));
  }
  // the median 8 (S first <= 0.5); the lower edge is at or below 0.5 from the first step, the
  // upper edge never falls that far: that end is not reached
  const SurvivalMedian m = kaplan_meier_median(runs);
  CHECK(m.median == 8);
  CHECK(m.low == 2);
  CHECK(m.high == kInf);
}

TEST_CASE("kaplan_meier_median_interval_and_edge_cases") {
  // runs t = 1..20, censored where t % 4 == 0; by hand as above: S first <= 0.5 at 13, the
  // lower edge at 6 (0.489), the upper edge at 17 (0.472)
  std::vector<SurvivalObservation> runs;
  for (int t = 1; t <= 20; ++t) runs.push_back({static_cast<double>(t), t % 4 != 0});
  const SurvivalMedian m = kaplan_meier_median(runs);
  CHECK(m.median == 13);
  CHECK(m.low == 6);
  CHECK(m.high == 17);
  // 24 runs, events at 1..24: S(12) is 1/2 exactly, but the product 23/24 * 22/23 * ...
  // rounds to 0.5000000000000001 in doubles; the median is still 12
  std::vector<SurvivalObservation> uncensored;
  for (int t = 1; t <= 24; ++t) uncensored.push_back({static_cast<double>(t), true});
  CHECK(kaplan_meier_median(uncensored).median == 12);
  // every run at risk has its event: S = 0 and the band is [0, 0]
  const std::vector<SurvivalStep> all = kaplan_meier(observations({{1, true}, {2, true}}));
  REQUIRE(all.size() == 2);
  CHECK(all[1].survival == 0.0);
  CHECK(all[1].low == 0.0);
  CHECK(all[1].high == 0.0);
  // no event: no step, and no end of the median is reached
  CHECK(kaplan_meier(observations({{5, false}, {7, false}})).empty());
  const SurvivalMedian none = kaplan_meier_median({});
  CHECK(none.median == kInf);
  CHECK(none.low == kInf);
  CHECK(none.high == kInf);
  CHECK_THROWS_AS(kaplan_meier(observations({{kInf, true}})), std::invalid_argument);
}

TEST_CASE("log_rank_matches_the_textbook_formula_by_hand") {
  // scipy 1.10 has no logrank (1.11 does), so by hand in Python: at each event time of the
  // pooled runs, O - E += d_a - d n_a / n and V += d (n_a / n) (1 - n_a / n) (n - d) / (n - 1);
  // chi2 = (O - E)^2 / V, p = stats.chi2.sf(chi2, 1), p_sooner = stats.norm.cdf(-(O-E)/sqrt(V))
  const auto a =
      observations({{2, true}, {3, true}, {3, false}, {4, true}, {6, true}, {7, false}, {9, true}});
  const auto b = observations({{3, true},
                               {5, false},
                               {6, true},
                               {8, true},
                               {10, false},
                               {11, true},
                               {12, false},
                               {12, false}});
  const LogRankResult r = log_rank(a, b);
  CHECK(r.observed_minus_expected == near(2.2792207792207795));
  CHECK(r.variance == near(1.6201909346065189));
  CHECK(r.statistic == near(3.2063180020775777));
  CHECK(r.p_two_sided == near(0.07335438424265489));
  CHECK(r.p_sooner() == near(0.03667719212132738));
  // the groups swapped: the same statistic, the opposite sign
  const LogRankResult s = log_rank(b, a);
  CHECK(s.observed_minus_expected == near(-2.2792207792207795));
  CHECK(s.statistic == near(3.2063180020775777));
  CHECK(s.p_sooner() == near(1 - 0.03667719212132738));
  // no event at all: nothing to compare
  const LogRankResult none = log_rank(observations({{4, false}}), observations({{5, false}}));
  CHECK(none.variance == 0.0);
  CHECK(none.p_two_sided == 1.0);
  CHECK(none.p_sooner() == 1.0);
}

TEST_CASE("interquartile_mean_is_scipy_trim_mean_of_a_quarter") {
  // stats.trim_mean(x, 0.25): floor(n / 4) dropped from each end
  CHECK(interquartile_mean({8, 1, 7, 2, 6, 3, 5, 4}) == near(4.5));  // mean(3, 4, 5, 6)
  CHECK(interquartile_mean({5, 1, 9, 3, 7}) == near(5.0));           // mean(3, 5, 7)
  CHECK(interquartile_mean({2, 8, 4}) == near(14.0 / 3.0));          // nothing dropped
  CHECK(interquartile_mean({1, 2, 3, 4, 5, 6, 7, 8, 100, -50}) == near(4.5));
  CHECK(std::isnan(interquartile_mean({})));
  // a diverged quarter is dropped; more than a quarter diverged: the IQM diverges too
  CHECK(interquartile_mean({1, 2, 3, kInf}) == near(2.5));
  CHECK(interquartile_mean({1, 2, kInf, kInf}) == kInf);
  CHECK_THROWS_AS(interquartile_mean({1.0, std::nan("")}), std::invalid_argument);
  // pooled over strata, stats.trim_mean(numpy.concatenate(strata), 0.25)
  CHECK(pooled_interquartile_mean({{8, 1, 7}, {2, 6}, {}, {3, 5, 4}}) == near(4.5));
}

TEST_CASE("stratified_bootstrap_is_reproducible_and_keeps_the_strata") {
  const std::vector<std::vector<double>> strata = {{3.0, 1.0, 4.0, 1.5, 5.0, 9.0, 2.6},
                                                   {5.3, 5.8, 9.7, 9.3, 2.3}};
  const BootstrapInterval first = stratified_bootstrap(strata, pooled_interquartile_mean, 500, 7);
  const BootstrapInterval again = stratified_bootstrap(strata, pooled_interquartile_mean, 500, 7);
  CHECK(first.estimate == again.estimate);
  CHECK(first.low == again.low);
  CHECK(first.high == again.high);
  // stats.trim_mean(numpy.concatenate(strata), 0.25)
  CHECK(first.estimate == near(4.283333333333333));
  CHECK(first.low < first.estimate);
  CHECK(first.estimate < first.high);
  // Pinned: a Python copy of RandomStream (splitmix64 key folding, xoshiro256**) drawing
  // index min(int(u * n), n - 1) per value, stream (seed 7, run r) for resample r, then
  // numpy.percentile(iqms, [2.5, 97.5]) gave these; a change here changes every report.
  CHECK(first.low == near(2.7904166666666668));
  CHECK(first.high == near(7.010416666666664));
  const BootstrapInterval other = stratified_bootstrap(strata, pooled_interquartile_mean, 500, 8);
  CHECK((other.low != first.low || other.high != first.high));
  // a constant sample: every resample is the same, the interval degenerate
  const BootstrapInterval constant =
      stratified_bootstrap({{2.5, 2.5, 2.5}}, pooled_interquartile_mean, 100, 1);
  CHECK(constant.estimate == 2.5);
  CHECK(constant.low == 2.5);
  CHECK(constant.high == 2.5);
  // each stratum keeps its size: the pooled mean of {0 x 4} and {10 x 4} is always 5, which
  // resampling the pooled runs would not keep
  const auto mean = [](const std::vector<std::vector<double>>& s) {
    double sum = 0, n = 0;
    for (const auto& stratum : s) {
      for (double v : stratum) sum += v, n += 1;
    }
    return sum / n;
  };
  const BootstrapInterval kept =
      stratified_bootstrap({{0, 0, 0, 0}, {10, 10, 10, 10}}, mean, 200, 3);
  CHECK(kept.low == 5.0);
  CHECK(kept.high == 5.0);
  CHECK_THROWS_AS(stratified_bootstrap({{}, {}}, pooled_interquartile_mean, 10, 1),
                  std::invalid_argument);
  CHECK_THROWS_AS(stratified_bootstrap(strata, pooled_interquartile_mean, 0, 1),
                  std::invalid_argument);
}

// ---- comparisons that decide claims (peglab/stats/compare.hpp) ----

TEST_CASE("binomial_test_p_known_answers") {
  // scipy.stats.binomtest(8, 10, 0.5, alternative="greater").pvalue = 0.0546875
  CHECK(binomial_test_p(8, 10, 0.5, Alternative::greater) == doctest::Approx(0.0546875));
  // scipy.stats.binomtest(8, 10, 0.5).pvalue (two-sided) = 0.109375
  CHECK(binomial_test_p(8, 10, 0.5, Alternative::two_sided) == doctest::Approx(0.109375));
  // 3 of 3: 1/8; none of 3 "greater": 1; no trials: 1
  CHECK(binomial_test_p(3, 3, 0.5, Alternative::greater) == doctest::Approx(0.125));
  CHECK(binomial_test_p(0, 3, 0.5, Alternative::greater) == doctest::Approx(1.0));
  CHECK(binomial_test_p(0, 0, 0.5, Alternative::less) == 1.0);
}

TEST_CASE("seeds_for_one_rate_is_the_exact_tests_sample_size") {
  // by enumeration with scipy (binomtest's critical count, binom.sf / cdf for the power):
  // q = 0 -> 5, q = 0.8 -> 18, q = 0.3 -> 37, q = 1 -> 5 (alpha 0.05, power 0.8)
  CHECK(seeds_for_one_rate(0.0, 0.5) == 5);
  CHECK(seeds_for_one_rate(0.8, 0.5) == 18);
  CHECK(seeds_for_one_rate(0.3, 0.5) == 37);
  CHECK(seeds_for_one_rate(1.0, 0.5) == 5);
  CHECK(seeds_for_one_rate(0.5, 0.5) == 0);
}

TEST_CASE("compare_times_against_a_learner_that_repeats_one_run_is_a_sign_test") {
  // the constant learns at 96; the other side's 8 runs learn later: "a sooner" has none of
  // 8 on its side, so p against = 1/256 (binomial), p for = 1
  std::vector<SurvivalObservation> constant(8, {96, true}), later;
  for (int i = 1; i <= 8; ++i) later.push_back({400.0 + i, true});
  const Comparison c = compare_times(later, false, constant, true);
  CHECK(c.p_for == doctest::Approx(1.0));
  CHECK(c.p_against == doctest::Approx(1.0 / 256));
  CHECK(c.test.find("sign test") != std::string::npos);
  // a tie with the constant is dropped: nothing left, nothing decided
  const Comparison tie = compare_times(constant, false, constant, true);
  CHECK(tie.p_for == 1.0);
  CHECK(tie.p_against == 1.0);
  // a run censored before the constant's time cannot be placed and is dropped too
  const Comparison censored =
      compare_times({{50, false}, {10, true}}, false, {{96, true}, {96, true}}, true);
  CHECK(censored.p_for == doctest::Approx(0.5));  // 1 of 1 sooner
}

TEST_CASE("compare_times_of_two_samples_is_the_one_sided_log_rank_test") {
  // complete separation 3 vs 3 (textbook formula by hand): O - E = 1.85, V = 0.6775,
  // z = 2.2476, one-sided p = 1 - Phi(z) = 0.01230
  const std::vector<SurvivalObservation> a = {{100, true}, {110, true}, {120, true}};
  const std::vector<SurvivalObservation> b = {{400, true}, {410, true}, {420, true}};
  const Comparison c = compare_times(a, false, b, false);
  CHECK(c.p_for == doctest::Approx(0.01230).epsilon(1e-3));
  CHECK(c.p_against == doctest::Approx(1 - c.p_for));
  CHECK(c.test.find("log-rank") != std::string::npos);
}

TEST_CASE("combined_comparisons_intersection_union_and_union") {
  Comparison one, two;
  one.p_for = 0.01, one.p_against = 0.99, one.needed = 10;
  two.p_for = 0.2, two.p_against = 0.8, two.needed = 30;
  // every part: the larger p for; against, Bonferroni over the two parts
  const Comparison all = all_of({one, two}, "both");
  CHECK(all.p_for == doctest::Approx(0.2));
  CHECK(all.p_against == doctest::Approx(1.0));
  CHECK(all.needed == 30);  // both lean for the claim: the harder part decides
  // some part: the smaller p times the parts
  const Comparison some = some_of({one, two}, "either");
  CHECK(some.p_for == doctest::Approx(0.02));
  CHECK(some.needed == 10);
  // a part that leans against: the sample that decides that part
  two.p_for = 0.8, two.p_against = 0.2, two.needed = 12;
  CHECK(all_of({one, two}, "both").needed == 12);
}
