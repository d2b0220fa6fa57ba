#include "peglab/studies/seed_claims.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>

#include "peglab/core/errors.hpp"
#include "peglab/stats/stats.hpp"
#include "peglab/studies/disturbance.hpp"
#include "peglab/studies/landscape.hpp"
#include "peglab/studies/learning.hpp"

namespace peglab {
namespace {

// The seed report's names: its claims are about these
constexpr const char* kSeedTask = "peg_insertion";
constexpr const char* kDmp = "dmp";
constexpr const char* kLinear = "linear_gaussian";

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Claim {
  std::string group, engine, claim, verdict, numbers;
};

// A learner's rank score: more seeds learned first, then fewer rollouts to success
std::pair<double, double> rank_key(const RunSummary& s) {
  const double rate = s.seeds ? static_cast<double>(s.learned) / s.seeds : 0.0;
  const double median =
      s.rollouts.empty() ? std::numeric_limits<double>::infinity() : quantile(s.rollouts, 0.5);
  return {-rate, median};
}

std::string rate_text(const RunSummary& s) { return fmt::format("{}/{}", s.learned, s.seeds); }

// Median over seeds of the noise-free cost after at most `budget` rollouts (a run that
// stopped earlier, having learned, keeps its final cost)
double median_cost_at(const ResultStore& store, const std::string& group,
                      const std::string& backend, const std::string& learner, long budget) {
  std::map<std::string, double> cost_by_seed;
  for (const auto& row : store.query(fmt::format(
           "SELECT seed, rollouts, noise_free_cost FROM learning_iterations WHERE grp = '{}' AND "
           "backend = '{}' AND learner = '{}' ORDER BY seed, iteration",
           group, backend, learner))) {
    if (std::stol(row[1]) <= budget) {
      cost_by_seed[row[0]] = row[2].empty() ? kNaN : std::stod(row[2]);
    }
  }
  std::vector<double> costs;
  for (const auto& [seed, cost] : cost_by_seed) costs.push_back(cost);
  return costs.empty() ? kNaN : quantile(costs, 0.5);
}

void dmp_claims(const ResultStore& store, const LearningGroup& g, const std::string& b,
                const std::map<std::string, RunSummary>& sums, std::vector<Claim>& claims) {
  const auto& fd = sums.at("fd");
  const auto& re = sums.at("reinforce");
  const auto& pi = sums.at("pi2");
  const bool agree = rank_key(re) < rank_key(pi) && rank_key(pi) < rank_key(fd);
  claims.push_back(
      {g.name, b, "DMP: \"REINFORCE outperformed PI² which outperformed Finite Differences\"",
       agree ? "agrees" : "does not agree",
       fmt::format("Seeds learned: REINFORCE {}, PI² {}, FD {}; rollouts to success (median "
                   "[quartiles]): REINFORCE {}, PI² {}, FD {}.",
                   rate_text(re), rate_text(pi), rate_text(fd), median_iqr(re.rollouts),
                   median_iqr(pi.rollouts), median_iqr(fd.rollouts))});
  const long budget = 50;
  const double c_re = median_cost_at(store, g.name, b, "reinforce", budget);
  const double c_pi = median_cost_at(store, g.name, b, "pi2", budget);
  const double c_fd = median_cost_at(store, g.name, b, "fd", budget);
  const bool estimated = !std::isnan(c_re) && !std::isnan(c_pi) && !std::isnan(c_fd);
  claims.push_back({g.name, b, "DMP: \"REINFORCE converges on a small cost quickly\"",
                    !estimated                   ? "no estimate"
                    : c_re < c_pi && c_re < c_fd ? "agrees"
                                                 : "does not agree",
                    fmt::format("Median noise-free cost after {} rollouts: REINFORCE "
                                "{:.4g}, PI² {:.4g}, FD {:.4g}.",
                                budget, c_re, c_pi, c_fd)});
}

void linear_claims(const ResultStore& store, const LearningGroup& g, const std::string& b,
                   const std::map<std::string, RunSummary>& sums, std::vector<Claim>& claims) {
  const auto& fd = sums.at("fd");
  const auto& re = sums.at("reinforce");
  const long budget = 25;
  const double c_re = median_cost_at(store, g.name, b, "reinforce", budget);
  const double c_fd = median_cost_at(store, g.name, b, "fd", budget);
  claims.push_back(
      {g.name, b, "linear policy: \"REINFORCE is able to find a low cost region quicker\" than FD",
       std::isnan(c_re) || std::isnan(c_fd) ? "no estimate"
       : c_re < c_fd                        ? "agrees"
                                            : "does not agree",
       fmt::format("Median noise-free cost after {} rollouts: REINFORCE {:.4g}, FD {:.4g}. "
                   "Seeds learned: REINFORCE {} (rollouts {}), FD {} (rollouts {}); the seed "
                   "saw FD learn first in its one run and called it not significant.",
                   budget, c_re, c_fd, rate_text(re), median_iqr(re.rollouts), rate_text(fd),
                   median_iqr(fd.rollouts))});
}

// Which conclusions survive a change of the physics step: for groups that learn from the
// same experiment file with the same policy at different steps, each claim in both
std::string claims_across_steps(const std::vector<LearningGroup>& groups,
                                const std::vector<Claim>& claims) {
  std::string out;
  for (std::size_t a = 0; a < groups.size(); ++a) {
    for (std::size_t b = a + 1; b < groups.size(); ++b) {
      const LearningGroup& ga = groups[a];
      const LearningGroup& gb = groups[b];
      const int sa = ga.base.task->episode().substeps, sb = gb.base.task->episode().substeps;
      if (ga.experiment_path != gb.experiment_path || ga.base.policy_name != gb.base.policy_name ||
          sa == sb) {
        continue;
      }
      std::string rows;
      int same = 0, differ = 0;
      for (const Claim& ca : claims) {
        if (ca.group != ga.name) continue;
        for (const Claim& cb : claims) {
          if (cb.group != gb.name || cb.engine != ca.engine || cb.claim != ca.claim) continue;
          const bool kept = ca.verdict == cb.verdict;
          (kept ? same : differ) += 1;
          rows +=
              fmt::format("| {} | {} | {} | {} | {} |\n", ca.engine, ca.claim, ca.verdict,
                          cb.verdict, kept ? "same at both steps" : "depends on the physics step");
        }
      }
      if (rows.empty()) continue;
      const double period = ga.base.task->episode().control_period;
      out += fmt::format(
          "Which of these conclusions survive a change of the physics step: group `{}` ({} "
          "substeps, dt {:.3g} s) against group `{}` ({} substeps, dt {:.3g} s), same experiment "
          "file; {} verdict(s) the same at both steps, {} that depend on the step.\n\n",
          ga.name, sa, period / std::max(1, sa), gb.name, sb, period / std::max(1, sb), same,
          differ);
      out += fmt::format("| engine | claim | {} ({}) | {} ({}) | |\n|---|---|---|---|---|\n",
                         ga.name, sa, gb.name, sb);
      out += rows + "\n";
    }
  }
  return out;
}

// Fig. 4: "PI² has the noisiest updates": the learner with the fewest downhill arrows
void arrow_claims(const ResultStore& store, const SuiteContext& context, ReportWriter& out) {
  if (context.find<LandscapeStudy>("landscape") == nullptr) return;
  for (const std::string& b : context.backends()) {
    const auto stats = arrow_stats(store, load_value_grid(store, b), b);
    if (stats.empty() || stats.count("pi2") == 0) continue;
    std::string noisiest;
    double worst = 2.0;
    for (const auto& [learner, s] : stats) {
      if (s.steep == 0 || s.flat == 0) continue;  // no arrow in one part: no estimate
      if (s.down_fraction() < worst) {
        worst = s.down_fraction();
        noisiest = learner;
      }
    }
    out.claim(fmt::format(
        "- **{}, Fig. 4: \"PI² has the noisiest updates\"** — {}: the learner with the fewest "
        "downhill arrows is {}.",
        b,
        noisiest.empty()    ? "no estimate"
        : noisiest == "pi2" ? "agrees"
                            : "does not agree",
        noisiest.empty() ? "–" : noisiest));
  }
}

// Section 6: "the linear stochastic policy is much better suited for the task ... no matter
// what outside forces interact with the system": separated Wilson intervals at some
// magnitude, in one direction only
void robustness_claims(const ResultStore& store, const SuiteContext& context, ReportWriter& out) {
  for (const char* table : {"robustness", "stability"}) {
    const auto* study = context.find<DisturbanceStudy>(table);
    if (study == nullptr) continue;
    for (const std::string& b : context.backends()) {
      const auto curves = study->curves(store, b);
      if (curves.count(kDmp) == 0 || curves.count(kLinear) == 0) continue;
      bool linear_better = false, dmp_better = false;
      for (const PooledPoint& dp : curves.at(kDmp)) {
        for (const PooledPoint& lp : curves.at(kLinear)) {
          if (dp.magnitude != lp.magnitude) continue;
          const auto di = wilson_interval(dp.successes, dp.episodes);
          const auto li = wilson_interval(lp.successes, lp.episodes);
          linear_better = linear_better || li.first > di.second;
          dmp_better = dmp_better || di.first > li.second;
        }
      }
      const std::string verdict = linear_better && !dmp_better   ? "agrees"
                                  : dmp_better && !linear_better ? "does not agree"
                                                                 : "inconclusive";
      out.claim(fmt::format(
          "- **{}, section 6: \"the linear stochastic policy is much better suited for the task "
          "… no matter what outside forces interact with the system\"** — {} under {} (a verdict "
          "needs the Wilson intervals apart at some magnitude, and never the other way).",
          b, verdict, study->noise() ? "execution noise" : "pushes"));
    }
  }
}

}  // namespace

SeedClaimsStudy::SeedClaimsStudy(const SuiteContext& context) : context_(context) {
  context.file().require_leaf("seed_claims");
  context.file().require_keys_in("seed_claims", {});
}

void SeedClaimsStudy::report(const ResultStore& store, ReportWriter& out) const {
  const auto* learning = context_.find<LearningStudy>("learning");
  std::vector<Claim> claims;
  std::string other_tasks;
  for (const LearningGroup& g : learning->groups()) {
    if (g.base.task_name != kSeedTask) {
      other_tasks += fmt::format("{}`{}` (task `{}`)", other_tasks.empty() ? "" : ", ", g.name,
                                 g.base.task_name);
      continue;
    }
    for (const std::string& b : context_.backends()) {
      const auto sums = LearningStudy::summaries(store, g.name, b);
      auto has = [&](const char* l) { return sums.count(l) > 0; };
      if (g.base.policy_name == kDmp && has("fd") && has("reinforce") && has("pi2")) {
        dmp_claims(store, g, b, sums, claims);
      }
      if (g.base.policy_name == kLinear && has("fd") && has("reinforce")) {
        linear_claims(store, g, b, sums, claims);
      }
    }
  }
  if (!other_tasks.empty()) {
    out.claims_note(fmt::format(
        "The seed's comparisons of learners are not checked for groups {}: they are about its "
        "task, `{}`.",
        other_tasks, kSeedTask));
  }
  for (const Claim& c : claims) {
    const LearningGroup* g = learning->group(c.group);
    out.claim(fmt::format("- **{}, group {} ({} substeps), {}** — {}. {}", c.engine, c.group,
                          g->base.task->episode().substeps, c.claim, c.verdict, c.numbers));
  }
  arrow_claims(store, context_, out);
  robustness_claims(store, context_, out);
  out.after_claims(claims_across_steps(learning->groups(), claims));
}

StudyEntry SeedClaimsStudy::entry() {
  StudyEntry e;
  e.name = "seed_claims";
  e.description =
      "the seed report's comparisons (learners, arrows, DMP against linear policy), checked on "
      "the other studies' results (on with learning groups; no keys)";
  e.order = 90;
  e.load = [](SuiteContext& context) -> std::unique_ptr<Study> {
    const auto* learning = context.find<LearningStudy>("learning");
    if (learning == nullptr || learning->groups().empty()) return nullptr;
    return std::make_unique<SeedClaimsStudy>(context);
  };
  return e;
}

}  // namespace peglab
