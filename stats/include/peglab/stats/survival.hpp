#pragma once
// Time to an event with censoring: for a learning run, the rollouts until it first
// succeeded, censored at its last rollout when it did not (it learned, if ever, later than
// its budget). The Kaplan-Meier estimate counts every run, so a learner that learns 1 seed
// of 10 quickly does not look fast (docs/statistics.md).

#include <vector>

namespace peglab {

/// One run: the time (rollouts) of its event (learned) or of its censoring (not learned by
/// then).
struct SurvivalObservation {
  double time = 0;
  bool event = false;
};

/// The Kaplan-Meier survival curve just after `time` (one step per distinct event time):
/// runs at risk, events then, S(t) and its pointwise band at the requested level
/// (Greenwood's variance on the log(-log S) scale, as R's survival and lifelines; the band
/// is [S, S] where S is 0 or 1).
struct SurvivalStep {
  double time = 0;
  int at_risk = 0;
  int events = 0;
  double survival = 1;
  double low = 1, high = 1;
};

/// The curve's steps at the event times in increasing order (empty when no run had an
/// event). A run censored at an event time is at risk then. Throws std::invalid_argument for
/// a time that is not finite or a level outside (0, 1).
std::vector<SurvivalStep> kaplan_meier(const std::vector<SurvivalObservation>& runs,
                                       double level = 0.95);

/// The median time (the first event time where S <= 0.5, within 1e-9 for rounding) and its
/// interval (Brookmeyer and Crowley through the band: low is the first time the band's lower
/// edge falls to 0.5 or below, high the first time its upper edge does). An end that is not
/// reached within the data (or no data) is +infinity.
struct SurvivalMedian {
  double median = 0, low = 0, high = 0;
};
SurvivalMedian kaplan_meier_median(const std::vector<SurvivalObservation>& runs,
                                   double level = 0.95);

/// The log-rank test of two groups: the chi-square statistic with 1 degree of freedom, its
/// two-sided p-value, and observed minus expected events of group a (positive: a has its
/// events sooner, i.e. learns faster) with its variance. One-sided p-values follow from the
/// sign: p_one_sided(a sooner) = Phi(-(O-E)/sqrt(V)).
struct LogRankResult {
  double statistic = 0, p_two_sided = 1, observed_minus_expected = 0, variance = 0;
  /// One-sided p-value of the alternative that a has its events sooner than b; 1 when the
  /// variance is 0 (no event while both groups had runs at risk: nothing to compare).
  double p_sooner() const;
};
LogRankResult log_rank(const std::vector<SurvivalObservation>& a,
                       const std::vector<SurvivalObservation>& b);

/// Events needed in total (both groups) for a one-sided log-rank test at alpha with power
/// to detect a hazard ratio (Schoenfeld's formula, equal allocation); 0 for ratio 1.
/// Throws std::invalid_argument unless ratio > 0 and 0 < alpha < power < 1.
int events_for_log_rank(double hazard_ratio, double alpha = 0.05, double power = 0.8);

}  // namespace peglab
