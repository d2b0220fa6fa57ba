// The learning study's exports, figures and report part.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <tuple>

#include "peglab/core/errors.hpp"
#include "peglab/stats/bootstrap.hpp"
#include "peglab/stats/stats.hpp"
#include "peglab/stats/tests.hpp"
#include "peglab/studies/learning.hpp"

namespace peglab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double number(const std::string& text) { return text.empty() ? kNaN : std::stod(text); }
std::string cell(double v) { return std::isnan(v) ? "" : fmt::format("{}", v); }

// One run's noise-free cost against its rollouts so far, and whether it learned
struct Curve {
  std::vector<double> rollouts, cost;
  bool learned = false;
};

// (backend, learner) -> the runs of one group, by seed
std::map<std::pair<std::string, std::string>, std::vector<Curve>> curves_of(
    const ResultStore& store, const std::string& group) {
  std::map<std::pair<std::string, std::string>, std::vector<Curve>> out;
  std::string last_seed;
  for (const auto& row : store.query(fmt::format(
           "SELECT backend, learner, seed, rollouts, noise_free_cost, success FROM "
           "learning_iterations WHERE grp = '{}' ORDER BY backend, learner, seed, iteration",
           group))) {
    std::vector<Curve>& runs = out[{row[0], row[1]}];
    const std::string seed = row[0] + "/" + row[1] + "/" + row[2];
    if (runs.empty() || seed != last_seed) runs.emplace_back();
    last_seed = seed;
    runs.back().rollouts.push_back(number(row[3]));
    runs.back().cost.push_back(number(row[4]));
    runs.back().learned = runs.back().learned || row[5] == "1";
  }
  return out;
}

// Fig. 5's curve: at each rollout count any run reached, the median and quartiles over the
// runs of their cost then (a step function: the cost holds until the next iteration). A run
// that learned is carried forward at its final cost; one that stopped unlearned counts only
// up to its last rollout.
void write_curves(std::FILE* f, const std::string& group, const std::string& backend,
                  const std::string& learner, const std::vector<Curve>& runs) {
  std::vector<double> grid;
  for (const Curve& c : runs) grid.insert(grid.end(), c.rollouts.begin(), c.rollouts.end());
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  for (const double at : grid) {
    std::vector<double> costs;
    for (const Curve& c : runs) {
      const auto it = std::upper_bound(c.rollouts.begin(), c.rollouts.end(), at);
      if (it == c.rollouts.begin() || (!c.learned && at > c.rollouts.back())) continue;
      costs.push_back(c.cost[static_cast<std::size_t>(it - c.rollouts.begin()) - 1]);
    }
    if (costs.empty()) continue;
    fmt::print(f, "{},{},{},{},{},{},{},{}\n", group, backend, learner, at, costs.size(),
               quantile(costs, 0.25), quantile(costs, 0.5), quantile(costs, 0.75));
  }
}

// An end of an interval that the data do not reach is written as "inf"
std::string km_cell(double v) { return std::isinf(v) ? "inf" : cell(v); }

void write_summary(std::FILE* f, const LearningGroup& g, const std::string& backend,
                   const std::string& learner, const RunSummary& s) {
  const auto q = [&](double p) { return s.rollouts.empty() ? kNaN : quantile(s.rollouts, p); };
  // the success line is the Kaplan-Meier median over all seeds: drawn when at least half
  // of them learned
  const SurvivalMedian km = kaplan_meier_median(s.to_success);
  fmt::print(f, "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", g.name, g.base.policy_name, backend,
             learner, s.seeds, s.learned, cell(q(0.5)), cell(q(0.25)), cell(q(0.75)),
             cell(s.final_costs.empty() ? kNaN : quantile(s.final_costs, 0.5)),
             std::isinf(km.median) ? "" : cell(km.median), km_cell(km.median), km_cell(km.low),
             km_cell(km.high));
}

// The fraction of seeds learned against rollouts (1 - the Kaplan-Meier survival), with
// its pointwise band: a row at 0, one per event time, one at the last rollout of any run
void write_success(std::FILE* f, const std::string& group, const std::string& backend,
                   const std::string& learner, const RunSummary& s) {
  const auto row = [&](double t, int at_risk, int events, double surv, double lo, double hi) {
    fmt::print(f, "{},{},{},{},{},{},{},{},{}\n", group, backend, learner, t, at_risk, events,
               1 - surv, 1 - hi, 1 - lo);
  };
  row(0, s.seeds, 0, 1, 1, 1);
  double last = 0, surv = 1, lo = 1, hi = 1;
  for (const SurvivalObservation& o : s.to_success) last = std::max(last, o.time);
  for (const SurvivalStep& step : kaplan_meier(s.to_success)) {
    row(step.time, step.at_risk, step.events, step.survival, step.low, step.high);
    surv = step.survival, lo = step.low, hi = step.high;
  }
  row(last, 0, 0, surv, lo, hi);
}

std::FILE* open_csv(const std::filesystem::path& path, const char* header) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw RunError("cannot write '" + path.string() + "'");
  fmt::print(f, "{}\n", header);
  return f;
}

void close_csv(std::FILE* f, const std::filesystem::path& path) {
  if (std::fclose(f) != 0) throw RunError("cannot write '" + path.string() + "'");
}

constexpr int kResamples = 2000;             // percentile intervals steady to about 0.01
constexpr std::uint64_t kBootstrapSeed = 1;  // fixed: the same report on any machine

// Per engine, each run's final noise-free cost over its initial one (lower is better; a
// ratio, so engines whose costs differ in scale pool), for one learner of a group
std::vector<std::vector<double>> normalised_costs(const ResultStore& store,
                                                  const std::string& group,
                                                  const std::vector<std::string>& backends,
                                                  const std::string& learner) {
  std::vector<std::vector<double>> strata;
  for (const std::string& b : backends) {
    std::vector<double>& runs = strata.emplace_back();
    for (const auto& row : store.query(fmt::format(
             "SELECT r.final_noise_free_cost, i.noise_free_cost FROM learning_runs r JOIN "
             "learning_iterations i ON i.key = r.key AND i.iteration = 0 WHERE r.grp = '{}' AND "
             "r.backend = '{}' AND r.learner = '{}' ORDER BY r.seed",
             group, b, learner))) {
      const double final_cost = number(row[0]), initial = number(row[1]);
      // a diverged run (no cost) ends worst
      runs.push_back(std::isnan(final_cost) || !(initial > 0)
                         ? std::numeric_limits<double>::infinity()
                         : final_cost / initial);
    }
  }
  return strata;
}

struct Aggregate {
  std::string learner, other;  ///< other empty: the learner's IQM
  BootstrapInterval value;
};

// rliable's aggregates over engines and seeds: each learner's IQM of the normalised final
// cost, and for each pair the probability that a run of one ends lower than a run of the
// other on the same engine (averaged over engines), with stratified bootstrap intervals
std::vector<Aggregate> aggregates(const ResultStore& store, const LearningGroup& g,
                                  const std::vector<std::string>& backends) {
  std::vector<Aggregate> out;
  std::map<std::string, std::vector<std::vector<double>>> by_learner;
  for (const std::string& l : g.learners) {
    by_learner[l] = normalised_costs(store, g.name, backends, l);
    if (by_learner[l].empty() || by_learner[l].front().empty()) continue;
    out.push_back({l, "",
                   stratified_bootstrap(by_learner[l], pooled_interquartile_mean, kResamples,
                                        kBootstrapSeed)});
  }
  const auto improvement = [](const std::vector<std::vector<double>>& strata) {
    double sum = 0;  // strata: engine 1's learner a, engine 1's learner b, engine 2's a, ...
    for (std::size_t e = 0; e + 1 < strata.size(); e += 2) {
      sum += probability_of_improvement(strata[e], strata[e + 1]);
    }
    return sum / static_cast<double>(strata.size() / 2);
  };
  for (std::size_t a = 0; a < g.learners.size(); ++a) {
    for (std::size_t b = a + 1; b < g.learners.size(); ++b) {
      const auto& sa = by_learner[g.learners[a]];
      const auto& sb = by_learner[g.learners[b]];
      std::vector<std::vector<double>> strata;
      bool complete = true;
      for (std::size_t e = 0; e < sa.size(); ++e) {
        complete = complete && !sa[e].empty() && !sb[e].empty();
        strata.push_back(sa[e]);
        strata.push_back(sb[e]);
      }
      if (!complete || strata.empty()) continue;
      out.push_back({g.learners[a], g.learners[b],
                     stratified_bootstrap(strata, improvement, kResamples, kBootstrapSeed)});
    }
  }
  return out;
}

}  // namespace

std::string km_text(const SurvivalMedian& m) {
  const auto one = [](double v) {
    return std::isinf(v) ? std::string("∞") : fmt::format("{:.0f}", v);
  };
  return fmt::format("{} [{}, {}]", one(m.median), one(m.low), one(m.high));
}

void LearningStudy::report_aggregates(const ResultStore& store, const LearningGroup& g,
                                      ReportWriter& out) const {
  const std::vector<Aggregate> all = aggregates(store, g, context_.backends());
  if (all.empty()) return;
  std::string iqm, pairs;
  for (const Aggregate& a : all) {
    const std::string text =
        fmt::format("{:.3g} [{:.3g}, {:.3g}]", a.value.estimate, a.value.low, a.value.high);
    if (a.other.empty()) {
      iqm += fmt::format("{}{} {}", iqm.empty() ? "" : "; ", a.learner, text);
    } else {
      pairs +=
          fmt::format("{}{} below {}: {}", pairs.empty() ? "" : "; ", a.learner, a.other, text);
    }
  }
  out.line(fmt::format(
      "Over engines and seeds (Agarwal et al. 2021): the interquartile mean of each run's final "
      "noise-free cost over its initial one, {}; the probability that a run of one learner ends "
      "at a lower cost than a run of the other on the same engine, averaged over engines, {}. "
      "In brackets: 95% stratified bootstrap intervals (engines as strata, {} resamples; "
      "`csv/learning_aggregates.csv`).",
      iqm, pairs.empty() ? "–" : pairs, kResamples));
  out.line();
}

void LearningStudy::export_csv(const ResultStore& store, const std::filesystem::path& csv) const {
  store.export_csv(
      "SELECT grp AS \"group\", backend, policy, learner, seed, iteration, rollouts, "
      "batch_mean_cost, "
      "noise_free_cost, success, excluded FROM learning_iterations ORDER BY grp, backend, "
      "learner, seed, iteration",
      (csv / "learning_iterations.csv").string());
  store.export_csv(
      "SELECT grp AS \"group\", backend, policy, learner, seed, learned, rollouts_to_success, "
      "iterations, "
      "final_noise_free_cost, theta FROM learning_runs ORDER BY grp, backend, learner, seed",
      (csv / "learning_runs.csv").string());
  std::FILE* summary = open_csv(csv / "learning_summary.csv",
                                "group,policy,backend,learner,seeds,learned,rollouts_median,"
                                "rollouts_q25,rollouts_q75,final_cost_median,success_line,"
                                "km_median,km_low,km_high");
  std::FILE* curves =
      open_csv(csv / "learning_curves.csv", "group,backend,learner,rollouts,runs,q25,median,q75");
  std::FILE* aggregate =
      open_csv(csv / "learning_aggregates.csv", "group,learner,other,statistic,estimate,low,high");
  std::FILE* success = open_csv(csv / "success_curves.csv",
                                "group,backend,learner,rollouts,at_risk,learned_now,"
                                "fraction_learned,low,high");
  for (const LearningGroup& g : groups_) {
    for (const std::string& b : context_.backends()) {
      const auto sums = summaries(store, g.name, b);
      for (const std::string& l : g.learners) {
        if (sums.count(l) == 0) continue;
        write_summary(summary, g, b, l, sums.at(l));
        write_success(success, g.name, b, l, sums.at(l));
      }
    }
    for (const Aggregate& a : aggregates(store, g, context_.backends())) {
      fmt::print(aggregate, "{},{},{},{},{},{},{}\n", g.name, a.learner, a.other,
                 a.other.empty() ? "iqm_normalised_final_cost" : "probability_of_lower_cost",
                 cell(a.value.estimate), cell(a.value.low), cell(a.value.high));
    }
    for (const auto& [which, runs] : curves_of(store, g.name)) {
      write_curves(curves, g.name, which.first, which.second, runs);
    }
  }
  close_csv(summary, csv / "learning_summary.csv");
  close_csv(curves, csv / "learning_curves.csv");
  close_csv(success, csv / "success_curves.csv");
  close_csv(aggregate, csv / "learning_aggregates.csv");
}

std::vector<FigureSpec> LearningStudy::figures(const ResultStore&) const {
  std::vector<FigureSpec> out;
  for (const LearningGroup& g : groups_) {
    out.push_back({"fig5_" + g.name + ".png",
                   "learning_curves",
                   {g.name},
                   fmt::format("Fig. 5: learning curves of group {} ({} policy)", g.name,
                               g.base.policy_name)});
    out.push_back({"success_" + g.name + ".png",
                   "success_curves",
                   {g.name},
                   fmt::format("seeds learned against rollouts, group {} (Kaplan-Meier, runs "
                               "that did not learn censored at their budget; 95% band)",
                               g.name)});
  }
  return out;
}

void LearningStudy::report(const ResultStore& store, ReportWriter& out) const {
  for (const LearningGroup& g : groups_) {
    out.line(fmt::format("## Learning: {} ({} policy, {} physics substeps per control step)",
                         g.name, g.base.policy_name, g.base.task->episode().substeps));
    out.line();
    out.line(
        fmt::format("Success: seeds whose noise-free rollout passed the success test of task "
                    "`{}` within the budget. Rollouts to success: the Kaplan-Meier median over "
                    "all seeds (a run that did not learn is censored at its last rollout, so "
                    "it counts) with its 95% interval (Brookmeyer-Crowley; ∞: not reached "
                    "within the budget), and the median [quartiles] over the learned seeds. "
                    "Final cost: noise-free cost at the end of each run, median over all seeds. "
                    "Distinct: runs that differ (a noise-free learner repeats one run for "
                    "every seed). Data: `csv/learning_runs.csv`, `csv/learning_iterations.csv`, "
                    "`csv/learning_summary.csv`, `csv/success_curves.csv`.",
                    g.base.task_name));
    out.line();
    out.line(
        "| engine | learner | success | distinct runs | rollouts to success, Kaplan-Meier "
        "median [95%] | of the learned seeds | final cost |");
    out.line("|---|---|---|---|---|---|---|");
    for (const std::string& b : context_.backends()) {
      const auto sums = summaries(store, g.name, b);
      for (const std::string& l : g.learners) {
        const auto it = sums.find(l);
        if (it == sums.end()) continue;
        const RunSummary& s = it->second;
        out.line(fmt::format("| {} | {} | {}/{} | {} | {} | {} | {:.4g} |", b, l, s.learned,
                             s.seeds, s.distinct_runs, km_text(kaplan_meier_median(s.to_success)),
                             median_iqr(s.rollouts), quantile(s.final_costs, 0.5)));
      }
    }
    out.line();
    report_aggregates(store, g, out);
    const auto index = static_cast<std::size_t>(&g - groups_.data());
    for (std::size_t k : {2 * index, 2 * index + 1}) {
      const FigureSpec fig = figures(store)[k];
      out.figure(fig.file, fig.caption);
    }
  }
}

}  // namespace peglab
