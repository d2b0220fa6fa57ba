#include "peglab/stats/survival.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>

#include "checks.hpp"
#include "peglab/stats/tests.hpp"

namespace peglab {
namespace {

using detail::require;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// S reaches 0.5 "within rounding": 9/10 * 8/9 * ... * 5/6 may land just above 0.5.
constexpr double kHalfTolerance = 1e-9;

struct GroupedRun {
  double time = 0;
  bool event = false;
  int group = 0;  // 0 or 1
};

// Who is at risk just before `time`, and how many events happen then, per group.
struct RiskSet {
  double time = 0;
  int at_risk[2] = {0, 0};
  int events[2] = {0, 0};
};

void add_group(std::vector<GroupedRun>& runs, const std::vector<SurvivalObservation>& group,
               int index) {
  for (const SurvivalObservation& r : group) {
    require(std::isfinite(r.time), "survival: a time is not a finite number");
    runs.push_back({r.time, r.event, index});
  }
}

// The risk sets at the distinct event times in increasing order. A run censored at an event
// time is still at risk then (the convention of R's survival and lifelines).
std::vector<RiskSet> risk_sets(std::vector<GroupedRun> runs) {
  std::sort(runs.begin(), runs.end(),
            [](const GroupedRun& x, const GroupedRun& y) { return x.time < y.time; });
  int remaining[2] = {0, 0};
  for (const GroupedRun& r : runs) ++remaining[r.group];
  std::vector<RiskSet> sets;
  for (std::size_t first = 0; first < runs.size();) {
    RiskSet set{runs[first].time, {remaining[0], remaining[1]}, {0, 0}};
    std::size_t end = first;
    for (; end < runs.size() && runs[end].time == set.time; ++end) {
      if (runs[end].event) ++set.events[runs[end].group];
      --remaining[runs[end].group];
    }
    if (set.events[0] + set.events[1] > 0) sets.push_back(set);
    first = end;
  }
  return sets;
}

// The pointwise band on the log(-log S) scale: S^exp(+z sigma) is the lower edge, since
// S < 1 and a larger exponent makes it smaller.
std::pair<double, double> log_log_band(double survival, double greenwood, double z) {
  if (survival <= 0 || survival >= 1) return {survival, survival};
  const double sigma = std::sqrt(greenwood) / std::abs(std::log(survival));
  return {std::pow(survival, std::exp(z * sigma)), std::pow(survival, std::exp(-z * sigma))};
}

}  // namespace

std::vector<SurvivalStep> kaplan_meier(const std::vector<SurvivalObservation>& runs, double level) {
  require(detail::open_unit(level), "kaplan_meier: level must be in (0, 1)");
  const double z = normal_quantile(1 - (1 - level) / 2);
  std::vector<GroupedRun> grouped;
  add_group(grouped, runs, 0);
  std::vector<SurvivalStep> steps;
  double survival = 1, greenwood = 0;
  for (const RiskSet& set : risk_sets(std::move(grouped))) {
    const double n = set.at_risk[0], d = set.events[0];
    survival *= 1 - d / n;
    // Greenwood's sum for var(log S); when every run at risk has its event S is 0 and the
    // band is [0, 0], so the undefined term is never needed
    if (n > d) greenwood += d / (n * (n - d));
    const auto [low, high] = log_log_band(survival, greenwood, z);
    steps.push_back({set.time, set.at_risk[0], set.events[0], survival, low, high});
  }
  return steps;
}

SurvivalMedian kaplan_meier_median(const std::vector<SurvivalObservation>& runs, double level) {
  SurvivalMedian m{kInfinity, kInfinity, kInfinity};
  const auto first_at_half = [](double& end, double value, double time) {
    if (end == kInfinity && value <= 0.5 + kHalfTolerance) end = time;
  };
  for (const SurvivalStep& step : kaplan_meier(runs, level)) {
    first_at_half(m.median, step.survival, step.time);
    first_at_half(m.low, step.low, step.time);    // the lower edge falls first
    first_at_half(m.high, step.high, step.time);  // the upper edge last
  }
  return m;
}

double LogRankResult::p_sooner() const {
  if (variance <= 0) return 1.0;  // no event where both groups had runs at risk: no evidence
  return boost::math::cdf(boost::math::normal_distribution<double>(),
                          -observed_minus_expected / std::sqrt(variance));
}

LogRankResult log_rank(const std::vector<SurvivalObservation>& a,
                       const std::vector<SurvivalObservation>& b) {
  std::vector<GroupedRun> grouped;
  add_group(grouped, a, 0);
  add_group(grouped, b, 1);
  LogRankResult result;
  for (const RiskSet& set : risk_sets(std::move(grouped))) {
    const double n = set.at_risk[0] + set.at_risk[1], d = set.events[0] + set.events[1];
    const double share = set.at_risk[0] / n;  // a's share of the runs at risk
    result.observed_minus_expected += set.events[0] - d * share;
    // the hypergeometric variance of a's events given the margins (0 for one run at risk)
    if (n > 1) result.variance += d * share * (1 - share) * (n - d) / (n - 1);
  }
  if (result.variance > 0) {
    result.statistic =
        result.observed_minus_expected * result.observed_minus_expected / result.variance;
    result.p_two_sided = boost::math::cdf(boost::math::complement(
        boost::math::chi_squared_distribution<double>(1), result.statistic));
  }
  return result;
}

int events_for_log_rank(double hazard_ratio, double alpha, double power) {
  require(hazard_ratio > 0 && std::isfinite(hazard_ratio),
          "events_for_log_rank: the hazard ratio must be a positive number");
  const double z =
      detail::power_z_sum(alpha, power, "events_for_log_rank: need 0 < alpha < power < 1");
  if (hazard_ratio == 1) return 0;
  // Schoenfeld: D = (z_alpha + z_beta)^2 / (p (1 - p) log(HR)^2) with p = 1/2
  const double log_ratio = std::log(hazard_ratio);
  return detail::ceil_count(4 * z * z / (log_ratio * log_ratio));
}

}  // namespace peglab
