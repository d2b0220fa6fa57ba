#include "peglab/stats/compare.hpp"

#include <boost/math/distributions/binomial.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace peglab {
namespace {

constexpr double kPower = 0.8;

// The sign test of the runs on the favoured side of a constant against those on the other
// (ties with the constant already dropped): "for" is more on the favoured side than chance
Comparison sign_test(int favoured, int other, const std::string& what, double alpha) {
  Comparison c;
  const int n = favoured + other;
  c.p_for = binomial_test_p(favoured, n, 0.5, Alternative::greater);
  c.p_against = binomial_test_p(favoured, n, 0.5, Alternative::less);
  c.test = "one-sided sign test of " + what;
  c.needed = n == 0 ? -1 : seeds_for_one_rate(static_cast<double>(favoured) / n, 0.5, alpha);
  return c;
}

Comparison as_numbers(double a, double b, const std::string& what) {
  Comparison c;
  c.p_for = a < b ? 0.0 : 1.0;
  c.p_against = a > b ? 0.0 : 1.0;
  c.test = what + " compared as numbers (both sides repeat one run for every seed)";
  c.needed = a == b ? 0 : -1;
  return c;
}

// The constant outcome of a side that repeats one run: its first run's
SurvivalObservation constant_of(const std::vector<SurvivalObservation>& runs) {
  return runs.empty() ? SurvivalObservation{} : runs.front();
}

// Whether a run (time t, learned or censored) learned before the constant c: +1 before,
// -1 after, 0 undecided (a tie, or censored before c)
int before(const SurvivalObservation& run, const SurvivalObservation& c) {
  const double inf = std::numeric_limits<double>::infinity();
  const double t = run.event ? run.time : inf, tc = c.event ? c.time : inf;
  if (t == tc) return 0;
  if (t < tc) return 1;
  return run.event || run.time >= tc ? -1 : 0;  // censored before c: not known
}

}  // namespace

double binomial_test_p(int k, int n, double p0, Alternative alternative) {
  if (n <= 0) return 1.0;
  const boost::math::binomial_distribution<double> d(n, p0);
  const double upper = k == 0 ? 1.0 : boost::math::cdf(boost::math::complement(d, k - 1));
  const double lower = boost::math::cdf(d, k);
  if (alternative == Alternative::greater) return std::min(1.0, upper);
  if (alternative == Alternative::less) return std::min(1.0, lower);
  return std::min(1.0, 2 * std::min(upper, lower));
}

int seeds_for_one_rate(double q, double p0, double alpha, double power) {
  if (q == p0) return 0;
  const bool above = q > p0;
  const Alternative side = above ? Alternative::greater : Alternative::less;
  // the exact test's power at each n (a sawtooth in n): the first n that reaches `power`
  for (int n = 1; n <= 100000; ++n) {
    // the critical count, by bisection (the tail's p-value is monotone in k): above, the
    // smallest k the test rejects from; below, the largest
    int lo = 0, hi = n;
    if (binomial_test_p(above ? n : 0, n, p0, side) > alpha) continue;
    while (lo < hi) {
      const int mid = above ? (lo + hi) / 2 : (lo + hi + 1) / 2;
      const bool rejects = binomial_test_p(mid, n, p0, side) <= alpha;
      if (above) {
        rejects ? hi = mid : lo = mid + 1;
      } else {
        rejects ? lo = mid : hi = mid - 1;
      }
    }
    const boost::math::binomial_distribution<double> alt(n, q);
    const double reach =
        above ? (lo == 0 ? 1.0 : boost::math::cdf(boost::math::complement(alt, lo - 1)))
              : boost::math::cdf(alt, lo);
    if (reach >= power) return n;
  }
  return -1;
}

Comparison compare_times(const std::vector<SurvivalObservation>& a, bool a_repeats,
                         const std::vector<SurvivalObservation>& b, bool b_repeats, double alpha) {
  const auto inf = std::numeric_limits<double>::infinity();
  if (a_repeats && b_repeats) {
    const SurvivalObservation ca = constant_of(a), cb = constant_of(b);
    return as_numbers(ca.event ? ca.time : inf, cb.event ? cb.time : inf, "rollouts to success");
  }
  if (a_repeats || b_repeats) {
    const SurvivalObservation c = constant_of(a_repeats ? a : b);
    int favoured = 0, other = 0;
    for (const SurvivalObservation& run : a_repeats ? b : a) {
      const int side = before(run, c) * (a_repeats ? -1 : 1);  // +1: a sooner
      favoured += side > 0;
      other += side < 0;
    }
    return sign_test(favoured, other, "the runs' rollouts to success against the constant", alpha);
  }
  const LogRankResult lr = log_rank(a, b);
  Comparison c;
  c.test = "one-sided log-rank test of rollouts to success (censored at the budget)";
  if (lr.variance <= 0) return c;  // no event, or no information: nothing decides
  c.p_for = lr.p_sooner();
  c.p_against = 1 - c.p_for;
  int events = 0;
  for (const auto* side : {&a, &b}) {
    for (const SurvivalObservation& o : *side) events += o.event;
  }
  const double ratio = std::exp(lr.observed_minus_expected / lr.variance);  // Peto's estimate
  if (!(ratio > 0) || !std::isfinite(ratio)) return c;  // separation beyond doubles
  const int needed_events = events_for_log_rank(ratio, alpha, kPower);
  const double event_fraction =
      static_cast<double>(events) / static_cast<double>(a.size() + b.size());
  c.needed =
      needed_events == 0 ? 0 : static_cast<int>(std::ceil(needed_events / (2 * event_fraction)));
  return c;
}

Comparison compare_values(const std::vector<double>& a, bool a_repeats,
                          const std::vector<double>& b, bool b_repeats, double alpha) {
  if (a.empty() || b.empty()) return {};
  if (a_repeats && b_repeats) return as_numbers(a.front(), b.front(), "the values");
  if (a_repeats || b_repeats) {
    const double c = a_repeats ? a.front() : b.front();
    int favoured = 0, other = 0;
    for (const double v : a_repeats ? b : a) {
      const bool a_lower = a_repeats ? v > c : v < c;
      const bool a_higher = a_repeats ? v < c : v > c;
      favoured += a_lower;
      other += a_higher;
    }
    return sign_test(favoured, other, "the runs' values against the constant", alpha);
  }
  Comparison c;
  c.p_for = mann_whitney_p(a, b, Alternative::less);
  c.p_against = mann_whitney_p(a, b, Alternative::greater);
  c.test = "one-sided Mann-Whitney U test";
  c.needed = seeds_for_rank_test(probability_of_improvement(a, b), alpha, kPower);
  return c;
}

Comparison compare_rates(int k1, int n1, int k2, int n2, double alpha) {
  Comparison c;
  c.p_for = fisher_exact_p(k1, n1, k2, n2, Alternative::greater);
  c.p_against = fisher_exact_p(k1, n1, k2, n2, Alternative::less);
  c.test = "one-sided Fisher exact test";
  if (n1 > 0 && n2 > 0) {
    c.needed = seeds_for_two_rates(static_cast<double>(k1) / n1, static_cast<double>(k2) / n2,
                                   alpha, kPower);
  }
  return c;
}

Comparison compare_rate_to(int k, int n, double p0, double alpha) {
  Comparison c;
  c.p_for = binomial_test_p(k, n, p0, Alternative::greater);
  c.p_against = binomial_test_p(k, n, p0, Alternative::less);
  c.test = "one-sided exact binomial test";
  if (n > 0) c.needed = seeds_for_one_rate(static_cast<double>(k) / n, p0, alpha, kPower);
  return c;
}

Comparison reversed(Comparison c) {
  std::swap(c.p_for, c.p_against);
  return c;
}

namespace {

// The sample that would decide the direction the data lean to: every part if they all
// lean for the claim (all must be shown), else the readiest part that leans against it
// (one reversed part decides); 0 when a deciding part has no effect, -1 unknown
int needed_to_decide(const std::vector<Comparison>& parts, bool all_needed_for) {
  bool all_for = true;
  for (const Comparison& p : parts) all_for = all_for && p.p_for <= p.p_against;
  int needed = -1;
  for (const Comparison& p : parts) {
    const bool leans_for = p.p_for <= p.p_against;
    if (all_for && all_needed_for) {
      if (p.needed <= 0) return p.needed;
      needed = std::max(needed, p.needed);
    } else if (!leans_for || !all_needed_for) {
      if (p.needed > 0 && (needed <= 0 || p.needed < needed)) needed = p.needed;
      if (p.needed == 0 && needed < 0) needed = 0;
    }
  }
  return needed;
}

// "Some part holds" at family level: the smallest p times the parts, at most 1
double bonferroni(const std::vector<Comparison>& parts, double Comparison::*p) {
  double smallest = 1;
  for (const Comparison& part : parts) smallest = std::min(smallest, part.*p);
  return std::min(1.0, smallest * static_cast<double>(parts.size()));
}

}  // namespace

Comparison all_of(const std::vector<Comparison>& parts, const std::string& test) {
  Comparison c;
  c.test = test;
  if (parts.empty()) return c;
  c.p_for = 0;
  for (const Comparison& p : parts) c.p_for = std::max(c.p_for, p.p_for);
  c.p_against = bonferroni(parts, &Comparison::p_against);  // any part reversed
  c.needed = needed_to_decide(parts, true);
  return c;
}

Comparison some_of(const std::vector<Comparison>& parts, const std::string& test) {
  Comparison c;
  c.test = test;
  if (parts.empty()) return c;
  c.p_for = bonferroni(parts, &Comparison::p_for);
  c.p_against = bonferroni(parts, &Comparison::p_against);
  c.needed = needed_to_decide(parts, false);
  return c;
}

}  // namespace peglab
