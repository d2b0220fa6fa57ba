#include "peglab/studies/seed_claims.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "peglab/core/errors.hpp"
#include "peglab/stats/compare.hpp"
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

const std::map<std::string, std::string> kLabel = {
    {"fd", "FD"}, {"reinforce", "REINFORCE"}, {"pi2", "PI²"}};
std::string label(const std::string& learner) {
  const auto it = kLabel.find(learner);
  return it == kLabel.end() ? learner : it->second;
}

std::string group_scope(const LearningGroup& g) {
  return fmt::format("group {} ({} substeps)", g.name, g.base.task->episode().substeps);
}

bool repeats(const RunSummary& s) { return s.distinct_runs == 1 && s.seeds > 1; }

std::string seeds_text(const RunSummary& s) {
  return fmt::format("{} seeds{}", s.seeds, repeats(s) ? " (one distinct run)" : "");
}

// "N seeds per learner would decide it at the observed effect" (power 0.8, level 0.05)
// The level each test of a claim gets for counting the sample that would decide it:
// Bonferroni over its parts and the engines of its family (conservative next to Holm)
double level_each(std::size_t parts, std::size_t engines) {
  return kClaimAlpha / static_cast<double>(std::max<std::size_t>(1, parts * engines));
}

std::string needed_text(const Comparison& c, const std::string& unit) {
  return sample_to_decide(c.needed, unit + " per learner",
                          "each test at level 0.05 divided by the claim's parts and engines: a "
                          "conservative count");
}

Finding finding_of(const Comparison& c, std::string claim, std::string engine, std::string scope,
                   std::string effect, std::string sample, const std::string& unit) {
  Finding f;
  f.claim = std::move(claim);
  f.engine = std::move(engine);
  f.scope = std::move(scope);
  f.test = c.test;
  f.p_for = c.p_for;
  f.p_against = c.p_against;
  f.effect = std::move(effect);
  f.sample = std::move(sample);
  f.to_decide = needed_text(c, unit);
  return f;
}

// Each run's noise-free cost after at most `budget` rollouts (a run that stopped earlier,
// having learned, keeps its final cost), by seed
std::vector<double> costs_at(const ResultStore& store, const std::string& group,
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
  for (const auto& [seed, cost] : cost_by_seed) {
    if (!std::isnan(cost)) costs.push_back(cost);
  }
  return costs;
}

std::string time_text(const std::string& learner, const RunSummary& s) {
  return fmt::format("{} {}/{}, {}", label(learner), s.learned, s.seeds,
                     km_text(kaplan_meier_median(s.to_success)));
}

// "REINFORCE outperformed PI² which outperformed FD": rollouts to success with censoring
Finding ordering_claim(const LearningGroup& g, const std::string& b,
                       const std::map<std::string, RunSummary>& sums, std::size_t engines) {
  const double alpha = level_each(2, engines);
  const RunSummary &fd = sums.at("fd"), &re = sums.at("reinforce"), &pi = sums.at("pi2");
  const Comparison c = all_of(
      {compare_times(re.to_success, repeats(re), pi.to_success, repeats(pi), alpha),
       compare_times(pi.to_success, repeats(pi), fd.to_success, repeats(fd), alpha)},
      "REINFORCE sooner than PI² and PI² sooner than FD, both (intersection-union: the larger "
      "p; against: either reversed, Bonferroni), each by the one-sided log-rank test of "
      "rollouts to success with runs that did not learn censored at the budget, or the sign "
      "test against a learner that repeats one run");
  Finding f = finding_of(
      c, "DMP: \"REINFORCE outperformed PI² which outperformed Finite Differences\"", b,
      group_scope(g),
      fmt::format("learned, Kaplan-Meier median rollouts [95%]: {}; {}; {}",
                  time_text("reinforce", re), time_text("pi2", pi), time_text("fd", fd)),
      fmt::format("REINFORCE {}, PI² {}, FD {}", seeds_text(re), seeds_text(pi), seeds_text(fd)),
      "seeds");
  return f;
}

std::string costs_text(const std::string& learner, const std::vector<double>& costs) {
  return fmt::format("{} {:.4g}", label(learner), costs.empty() ? kNaN : quantile(costs, 0.5));
}

// One learner's costs after `budget` rollouts lower than each of the others'
Finding cost_claim(const ResultStore& store, const LearningGroup& g, const std::string& b,
                   const std::map<std::string, RunSummary>& sums,
                   const std::vector<std::string>& others, long budget, std::string claim,
                   std::size_t engines) {
  const double alpha = level_each(others.size(), engines);
  const std::vector<double> mine = costs_at(store, g.name, b, "reinforce", budget);
  std::vector<Comparison> parts;
  std::string effect = costs_text("reinforce", mine);
  std::string sample = "REINFORCE " + seeds_text(sums.at("reinforce"));
  bool estimated = !mine.empty();
  for (const std::string& o : others) {
    const std::vector<double> theirs = costs_at(store, g.name, b, o, budget);
    estimated = estimated && !theirs.empty();
    parts.push_back(
        compare_values(mine, repeats(sums.at("reinforce")), theirs, repeats(sums.at(o)), alpha));
    effect += ", " + costs_text(o, theirs);
    sample += ", " + label(o) + " " + seeds_text(sums.at(o));
  }
  const Comparison c = all_of(
      parts, fmt::format("REINFORCE's noise-free cost after {} rollouts lower than {} (each by "
                         "the one-sided Mann-Whitney U test over seeds, or the sign test against "
                         "a learner that repeats one run; intersection-union over them)",
                         budget, others.size() == 1 ? label(others[0]) + "'s" : "each other's"));
  Finding f =
      finding_of(c, std::move(claim), b, group_scope(g),
                 fmt::format("median cost after {} rollouts: {}", budget, effect), sample, "seeds");
  if (!estimated) f.p_for = f.p_against = kNaN;
  return f;
}

// Which conclusions survive a change of the physics step: for groups that learn from the
// same experiment file with the same policy at different steps, each claim in both
std::string claims_across_steps(const std::vector<LearningGroup>& groups,
                                const std::vector<std::pair<std::string, Finding>>& claims) {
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
      for (const auto& [group_a, ca] : claims) {
        if (group_a != ga.name) continue;
        for (const auto& [group_b, cb] : claims) {
          if (group_b != gb.name || cb.engine != ca.engine || cb.claim != ca.claim) continue;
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
          "file; {} verdict(s) the same at both steps, {} that differ (an inconclusive verdict "
          "at one step and a decided one at the other counts as differing).\n\n",
          ga.name, sa, period / std::max(1, sa), gb.name, sb, period / std::max(1, sb), same,
          differ);
      out += fmt::format("| engine | claim | {} ({}) | {} ({}) | |\n|---|---|---|---|---|\n",
                         ga.name, sa, gb.name, sb);
      out += rows + "\n";
    }
  }
  return out;
}

std::string arrows_text(const std::string& learner, const ArrowStats& s) {
  return fmt::format("{} {}/{}", label(learner), s.steep_down + s.flat_down, s.steep + s.flat);
}

// Fig. 4: "PI² has the noisiest updates": PI²'s arrows point downhill less often than each
// other learner's
std::vector<Finding> arrow_claims(const ResultStore& store, const SuiteContext& context) {
  std::vector<Finding> family;
  if (context.find<LandscapeStudy>("landscape") == nullptr) return family;
  for (const std::string& b : context.backends()) {
    const auto stats = arrow_stats(store, load_value_grid(store, b), b);
    if (stats.count("pi2") == 0 || stats.size() < 2) continue;
    const ArrowStats& pi = stats.at("pi2");
    const double alpha = level_each(stats.size() - 1, context.backends().size());
    std::vector<Comparison> parts;
    std::string effect = "downhill arrows: " + arrows_text("pi2", pi);
    for (const auto& [learner, s] : stats) {
      if (learner == "pi2") continue;
      parts.push_back(compare_rates(s.steep_down + s.flat_down, s.steep + s.flat,
                                    pi.steep_down + pi.flat_down, pi.steep + pi.flat, alpha));
      effect += ", " + arrows_text(learner, s);
    }
    const Comparison c = all_of(
        parts,
        "PI²'s arrows downhill less often than each other learner's (one-sided Fisher exact "
        "test on the arrows of the value grid, steep and flat parts pooled; intersection-union "
        "over the other learners)");
    family.push_back(finding_of(c, "Fig. 4: \"PI² has the noisiest updates\"", b, "", effect,
                                fmt::format("{} arrows per learner", pi.steep + pi.flat),
                                "arrows"));
  }
  return family;
}

// Section 6: "the linear stochastic policy is much better suited for the task ... no matter
// what outside forces interact with the system": the linear policy succeeds more often at
// some magnitude, and the DMP at none
std::vector<Finding> robustness_claims(const ResultStore& store, const SuiteContext& context,
                                       const DisturbanceStudy& study) {
  std::vector<Finding> family;
  for (const std::string& b : context.backends()) {
    const auto curves = study.curves(store, b);
    if (curves.count(kDmp) == 0 || curves.count(kLinear) == 0) continue;
    std::vector<Comparison> parts;
    std::string effect;
    int episodes = 0;
    for (const PooledPoint& dp : curves.at(kDmp)) {
      for (const PooledPoint& lp : curves.at(kLinear)) {
        if (dp.magnitude != lp.magnitude) continue;
        parts.push_back(
            compare_rates(lp.successes, lp.episodes, dp.successes, dp.episodes,
                          level_each(curves.at(kDmp).size(), context.backends().size())));
        effect += fmt::format("{}{:g}: {}/{} vs {}/{}", effect.empty() ? "" : "; ", lp.magnitude,
                              lp.successes, lp.episodes, dp.successes, dp.episodes);
        episodes = std::max({episodes, lp.episodes, dp.episodes});
      }
    }
    const Comparison c = some_of(
        parts,
        "the linear policy succeeds more often than the DMP at some magnitude, and the DMP more "
        "often at none (one-sided Fisher exact test per magnitude, Bonferroni over the "
        "magnitudes)");
    family.push_back(finding_of(
        c,
        "section 6: \"the linear stochastic policy is much better suited for the task … no "
        "matter what outside forces interact with the system\"",
        b, study.noise() ? "under execution noise" : "under pushes",
        "successes, linear vs DMP, by magnitude: " + effect,
        fmt::format("up to {} episodes per magnitude and policy", episodes), "episodes"));
  }
  return family;
}

}  // namespace

SeedClaimsStudy::SeedClaimsStudy(const SuiteContext& context) : context_(context) {
  context.file().require_leaf("seed_claims");
  context.file().require_keys_in("seed_claims", {});
}

// The learners' claims of one group, by claim: each a family over the engines
std::vector<std::vector<Finding>> learner_claims(const ResultStore& store, const LearningGroup& g,
                                                 const std::vector<std::string>& backends) {
  std::map<std::string, std::vector<Finding>> by_claim;
  std::vector<std::string> order;
  const auto add = [&](Finding f) {
    if (by_claim.count(f.claim) == 0) order.push_back(f.claim);
    by_claim[f.claim].push_back(std::move(f));
  };
  for (const std::string& b : backends) {
    const auto sums = LearningStudy::summaries(store, g.name, b);
    auto has = [&](const char* l) { return sums.count(l) > 0; };
    if (g.base.policy_name == kDmp && has("fd") && has("reinforce") && has("pi2")) {
      add(ordering_claim(g, b, sums, backends.size()));
      add(cost_claim(store, g, b, sums, {"pi2", "fd"}, 50,
                     "DMP: \"REINFORCE converges on a small cost quickly\"", backends.size()));
    }
    if (g.base.policy_name == kLinear && has("fd") && has("reinforce")) {
      Finding f = cost_claim(store, g, b, sums, {"fd"}, 25,
                             "linear policy: \"REINFORCE is able to find a low cost region "
                             "quicker\" than FD",
                             backends.size());
      f.details = "(The seed saw FD learn first in its one run and called it not significant.)";
      add(std::move(f));
    }
  }
  std::vector<std::vector<Finding>> out;
  for (const std::string& claim : order) out.push_back(std::move(by_claim[claim]));
  return out;
}

void SeedClaimsStudy::report(const ResultStore& store, ReportWriter& out) const {
  const auto* learning = context_.find<LearningStudy>("learning");
  std::vector<std::pair<std::string, Finding>> decided;  // (group, finding)
  std::string other_tasks;
  for (const LearningGroup& g : learning->groups()) {
    if (g.base.task_name != kSeedTask) {
      other_tasks += fmt::format("{}`{}` (task `{}`)", other_tasks.empty() ? "" : ", ", g.name,
                                 g.base.task_name);
      continue;
    }
    for (std::vector<Finding>& family : learner_claims(store, g, context_.backends())) {
      decide_family(family);
      for (const Finding& f : family) decided.emplace_back(g.name, f);
      out.claims(std::move(family));
    }
  }
  if (!other_tasks.empty()) {
    out.claims_note(fmt::format(
        "The seed's comparisons of learners are not checked for groups {}: they are about its "
        "task, `{}`.",
        other_tasks, kSeedTask));
  }
  out.claims(arrow_claims(store, context_));
  for (const char* table : {"robustness", "stability"}) {
    if (const auto* study = context_.find<DisturbanceStudy>(table)) {
      out.claims(robustness_claims(store, context_, *study));
    }
  }
  out.after_claims(claims_across_steps(learning->groups(), decided));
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
