// The learning study's exports, figures and report part.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <tuple>

#include "peglab/core/errors.hpp"
#include "peglab/stats/stats.hpp"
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

void write_summary(std::FILE* f, const LearningGroup& g, const std::string& backend,
                   const std::string& learner, const RunSummary& s) {
  const auto q = [&](double p) { return s.rollouts.empty() ? kNaN : quantile(s.rollouts, p); };
  // the median rollouts to success is drawn when at least half of the seeds learned
  const double line = 2 * s.learned >= s.seeds && s.learned > 0 ? q(0.5) : kNaN;
  fmt::print(f, "{},{},{},{},{},{},{},{},{},{},{}\n", g.name, g.base.policy_name, backend, learner,
             s.seeds, s.learned, cell(q(0.5)), cell(q(0.25)), cell(q(0.75)),
             cell(s.final_costs.empty() ? kNaN : quantile(s.final_costs, 0.5)), cell(line));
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

}  // namespace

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
                                "rollouts_q25,rollouts_q75,final_cost_median,success_line");
  std::FILE* curves =
      open_csv(csv / "learning_curves.csv", "group,backend,learner,rollouts,runs,q25,median,q75");
  for (const LearningGroup& g : groups_) {
    for (const std::string& b : context_.backends()) {
      const auto sums = summaries(store, g.name, b);
      for (const std::string& l : g.learners) {
        if (sums.count(l)) write_summary(summary, g, b, l, sums.at(l));
      }
    }
    for (const auto& [which, runs] : curves_of(store, g.name)) {
      write_curves(curves, g.name, which.first, which.second, runs);
    }
  }
  close_csv(summary, csv / "learning_summary.csv");
  close_csv(curves, csv / "learning_curves.csv");
}

std::vector<FigureSpec> LearningStudy::figures(const ResultStore&) const {
  std::vector<FigureSpec> out;
  for (const LearningGroup& g : groups_) {
    out.push_back({"fig5_" + g.name + ".png",
                   "learning_curves",
                   {g.name},
                   fmt::format("Fig. 5: learning curves of group {} ({} policy)", g.name,
                               g.base.policy_name)});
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
                    "`{}` within the budget. Rollouts: batch rollouts to success over the "
                    "learned seeds, median [quartiles]. Final cost: noise-free cost at the end "
                    "of each run, median over all seeds. Data: `csv/learning_runs.csv`, "
                    "`csv/learning_iterations.csv`, `csv/learning_summary.csv`.",
                    g.base.task_name));
    out.line();
    out.line("| engine | learner | success | rollouts to success | final cost |");
    out.line("|---|---|---|---|---|");
    for (const std::string& b : context_.backends()) {
      const auto sums = summaries(store, g.name, b);
      for (const std::string& l : g.learners) {
        const auto it = sums.find(l);
        if (it == sums.end()) continue;
        const RunSummary& s = it->second;
        out.line(fmt::format("| {} | {} | {}/{} | {} | {:.4g} |", b, l, s.learned, s.seeds,
                             median_iqr(s.rollouts), quantile(s.final_costs, 0.5)));
      }
    }
    out.line();
    const FigureSpec fig = figures(store)[static_cast<std::size_t>(&g - groups_.data())];
    out.figure(fig.file, fig.caption);
  }
}

}  // namespace peglab
