#include "peglab/studies/disturbance.hpp"

#include <fmt/format.h>

#include "peglab/core/errors.hpp"
#include "peglab/experiments/disturbances.hpp"
#include "peglab/studies/learning.hpp"

namespace peglab {

DisturbanceStudy::DisturbanceStudy(const SuiteContext& context, std::string table, bool noise,
                                   DisturbanceSpec spec)
    : context_(context), table_(std::move(table)), noise_(noise), spec_(std::move(spec)) {
  groups_ = LearningStudy::required(context, table_, "reruns learned policies")
                .groups_of(context.file(), table_);
}

std::vector<TableSpec> DisturbanceStudy::tables() const {
  return {{table_,
           {{"grp", ColumnType::text},
            {"policy", ColumnType::text},
            {"backend", ColumnType::text},
            {"learner", ColumnType::text},
            {"seed", ColumnType::integer},
            {"magnitude", ColumnType::real},
            {"samples", ColumnType::integer},
            {"successes", ColumnType::integer},
            {"diverged", ColumnType::integer}},
           {"grp", "backend", "learner", "seed", "magnitude"}}};
}

// A learned policy on its own engine under every magnitude's disturbances
Unit DisturbanceStudy::disturbance_unit(const LearningGroup& g, const std::string& backend,
                                        const std::string& learner, std::uint64_t seed,
                                        const ResultStore& store) const {
  Unit u;
  u.key = fmt::format("{}/{}/{}/{}/{}", table_, g.name, backend, learner, seed);
  u.kind = table_;
  u.expected_cost =
      static_cast<double>(spec_.magnitudes.size()) * spec_.samples * episode_cost(*g.base.task);
  const auto [theta, learned] =
      LearningStudy::learned_run(store, g.name, backend, learner, seed, u.kind);
  LearningProblem problem = with_learner(g.base, *g.experiment, learner);
  u.run = [this, problem = std::move(problem), theta, learned, group = g.name, backend, learner,
           seed]() -> std::vector<StoreRows> {
    StoreRows rows(table_);
    if (!learned) return {rows};  // only policies that learned the task
    ProblemRollouts rollouts(problem, &context_.catalog().backends.at(backend));
    for (const double magnitude : spec_.magnitudes) {
      const DisturbedCount c =
          count_disturbed(rollouts, spec_, magnitude, theta, seed, &suite_stop_flag());
      if (c.stopped) return {};
      rows.add({{"grp", group},
                {"policy", problem.policy_name},
                {"backend", backend},
                {"learner", learner},
                {"seed", static_cast<long long>(seed)},
                {"magnitude", magnitude},
                {"samples", static_cast<long long>(spec_.samples)},
                {"successes", static_cast<long long>(c.successes)},
                {"diverged", static_cast<long long>(c.diverged)}});
    }
    return {rows};
  };
  return u;
}

long DisturbanceStudy::dependent_count() const {
  long n = 0;
  for (const LearningGroup* g : groups_) {
    n += static_cast<long>(context_.backends().size() * g->learners.size() *
                           context_.seeds().size());
  }
  return n;
}

std::vector<Unit> DisturbanceStudy::plan_dependent(const ResultStore& store) const {
  std::vector<Unit> units;
  for (const LearningGroup* g : groups_) {
    for (const std::string& backend : context_.backends()) {
      for (const std::string& learner : g->learners) {
        for (std::uint64_t seed : context_.seeds()) {
          units.push_back(disturbance_unit(*g, backend, learner, seed, store));
        }
      }
    }
  }
  return units;
}

StudyEntry DisturbanceStudy::entry(bool noise) {
  StudyEntry e;
  e.name = noise ? "stability" : "robustness";
  e.description = noise ? "[stability]: learned policies under execution noise, success against "
                          "its sigma (section 6: \"very unstable\")"
                        : "[robustness]: learned policies under outside pushes, success against "
                          "their magnitude (section 6)";
  e.keys = {texts_param("groups", {}, {}, 0, 100, "learning groups whose policies (default: all)"),
            text_param("kind", noise ? "noise" : "impulse", {"impulse", "force", "noise"},
                       noise ? "noise only" : "impulse [m/s], force pulse [N] or noise [N]"),
            reals_param("magnitudes", {}, 0.0, 1e6, 1, 1000, "increasing"),
            real_param("duration", 0.1, 0.0, 1e3, "force pulse: tau [s]"),
            text_param("direction", "uniform", {"uniform", "lateral"}, "on the circle, or +-x"),
            text_param("timing", "window", {"window", "first_contact"},
                       "from the start, or after the first contact"),
            reals_param("window", {0.0, 0.0}, 0.0, 1e6, 2, 2, "[start, end] of the time [s]"),
            integer_param("count", 1, 1, 100, "disturbances per episode"),
            integer_param("samples", 20, 1, 100000, "episodes per magnitude and policy"),
            integer_param("seed", 1, 0, 1 << 30, "of the draws")};
  e.order = noise ? 61 : 60;
  e.figures_module = "disturbance_figures.py";
  e.figures_dir = builtin_figures_dir(PEGLAB_STUDY_SOURCE_DIR);
  e.load = [noise, name = e.name](SuiteContext& context) -> std::unique_ptr<Study> {
    const ExperimentFile& file = context.file();
    if (noise && file.has_key(name, "kind") && file.string(name, "kind") != "noise") {
      throw InputError(file.where(name, "kind") +
                       "[stability] is execution noise: kind must be \"noise\" (or left out); "
                       "pushes go in [robustness]");
    }
    auto spec = load_disturbance_spec(file, name, {"groups"}, noise ? "noise" : "impulse");
    if (!spec) return nullptr;
    return std::make_unique<DisturbanceStudy>(context, name, noise, std::move(*spec));
  };
  return e;
}

}  // namespace peglab
