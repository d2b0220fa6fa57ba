#include "peglab/studies/refinement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "peglab/core/errors.hpp"
#include "peglab/studies/landscape.hpp"

namespace peglab {
namespace {

const std::vector<std::string> kKeys = {
    "experiment",         "substeps",           "points",       "tolerance", "perturb", "samples",
    "reference_substeps", "landscape_substeps", "probe_samples"};

std::vector<ParamSpec> number_keys(int finest) {
  return {real_param("tolerance", 0.01, 1e-9, 1e3,
                     "deviation from the finest run that counts as converged [m, rad]"),
          real_param("perturb", 1e-6, 0.0, 1.0, "size of the start perturbations [m, rad]"),
          integer_param("samples", 4, 0, 1000, "perturbed reruns per step of a point"),
          integer_param("reference_substeps", finest, 1, kMaxSubsteps,
                        "substeps of the reference step (default: the ladder's finest)"),
          integer_param("probe_samples", 4, 0, 1000,
                        "perturbed reruns of landscape points near a change")};
}

// A point's ladders as rows: one per engine and rung (refinement), one per rung and pair of
// engines (refinement_pairs)
std::vector<StoreRows> refinement_rows(const RefinementStudy& study, std::size_t index,
                                       const std::string& at) {
  const auto point = static_cast<long long>(index);
  StoreRows rungs("refinement");
  for (const EngineLadder& e : study.engines) {
    for (const Rung& g : e.rungs) {
      rungs.add({{"point", point},
                 {"theta", at},
                 {"backend", e.backend},
                 {"substeps", static_cast<long long>(g.substeps)},
                 {"dt", g.dt},
                 {"outcome", std::string(outcome_name(g.outcome))},
                 {"x", g.final_state[0]},
                 {"y", g.final_state[1]},
                 {"theta_final", g.final_state[2]},
                 {"deviation", real_or_null(g.deviation)},
                 {"step_difference", real_or_null(g.step_difference)},
                 {"observed_order", real_or_null(g.order)},
                 {"impact_speed", g.impact_speed},
                 {"max_penetration", g.max_penetration},
                 {"perturbed", static_cast<long long>(g.perturbed)},
                 {"perturbed_successes", static_cast<long long>(g.perturbed_successes)},
                 {"perturbed_outcome_changes", static_cast<long long>(g.perturbed_outcome_changes)},
                 {"perturbed_spread", g.perturbed_spread},
                 {"converged_substeps", static_cast<long long>(e.converged_substeps())},
                 {"verdict", e.verdict},
                 {"reason", e.reason},
                 {"engine_order", real_or_null(e.order)}});
    }
  }
  StoreRows pairs("refinement_pairs");
  for (std::size_t k = 0; k < study.cross_engine.size(); ++k) {
    for (std::size_t p = 0; p < study.pairs.size(); ++p) {
      const auto [a, c] = study.pairs[p];
      const EngineLadder& ea = study.engines[static_cast<std::size_t>(a)];
      const EngineLadder& ec = study.engines[static_cast<std::size_t>(c)];
      pairs.add(
          {{"point", point},
           {"substeps", static_cast<long long>(study.settings.substeps[k])},
           {"backend_a", ea.backend},
           {"backend_b", ec.backend},
           {"distance", real_or_null(study.pair_distance[k][p])},
           {"same_outcome", static_cast<long long>(ea.rungs[k].outcome == ec.rungs[k].outcome)}});
    }
  }
  return {rungs, pairs};
}

}  // namespace

StepRefinementStudy::StepRefinementStudy(const SuiteContext& context) : context_(context) {
  const ExperimentFile& file = context.file();
  file.require_leaf("refinement");
  file.require_keys_in("refinement", kKeys);
  if (file.string("refinement", "experiment")) {
    experiment_ = context.experiment("refinement", experiment_path_);
    base_ = load_learning_problem(context.catalog(), *experiment_);
  } else if (const LandscapeStudy* l = landscape()) {
    experiment_path_ = l->experiment_path();
    experiment_ = std::make_shared<ExperimentFile>(ExperimentFile::load(experiment_path_));
    base_ = l->base();
  } else {
    throw InputError(file.where("refinement", "") +
                     "[refinement] needs 'experiment' (or a [landscape] whose experiment it uses)");
  }
  load_ladder();
  load_numbers();
  load_landscape_steps();
  const auto width = static_cast<std::size_t>(base_.initial.size());
  if (auto rows = file.real_rows("refinement", "points", width)) {
    for (const std::vector<double>& row : *rows) {
      points_.push_back(Eigen::Map<const Eigen::VectorXd>(row.data(), row.size()));
    }
  }
}

const LandscapeStudy* StepRefinementStudy::landscape() const {
  return context_.find<LandscapeStudy>("landscape");
}

void StepRefinementStudy::load_ladder() {
  const ExperimentFile& file = context_.file();
  if (auto ladder = file.integers("refinement", "substeps")) {
    settings_.substeps.clear();
    for (std::int64_t n : *ladder) {
      settings_.substeps.push_back(
          static_cast<int>(std::clamp<std::int64_t>(n, -1, kMaxSubsteps + 1)));
    }
  }
  try {
    validate_ladder(settings_.substeps, &base_.task->episode());
  } catch (const InputError& e) {
    throw InputError(file.where("refinement", "substeps") + e.what());
  }
}

void StepRefinementStudy::load_numbers() {
  const ExperimentFile& file = context_.file();
  const ParamSet p = read_numbers(file, "refinement", number_keys(settings_.substeps.back()));
  settings_.tolerance = p.real("tolerance");
  settings_.perturbation = p.real("perturb");
  settings_.samples = settings_.perturbation > 0.0 ? p.integer("samples") : 0;
  settings_.jobs = 1;  // the suite runs whole units in parallel
  reference_substeps_ = p.integer("reference_substeps");
  probe_samples_ = settings_.perturbation > 0.0 ? p.integer("probe_samples") : 0;
  const int own = base_.task->episode().substeps;
  if (reference_substeps_ == own) {
    throw InputError(file.where("refinement", "reference_substeps") +
                     fmt::format("the reference step must differ from the experiment's own "
                                 "({} substeps)",
                                 own));
  }
  try {
    validate_ladder({1, reference_substeps_}, &base_.task->episode());
  } catch (const InputError& e) {
    throw InputError(file.where("refinement", "reference_substeps") + e.what());
  }
}

void StepRefinementStudy::load_landscape_steps() {
  const ExperimentFile& file = context_.file();
  const int production = base_.task->episode().substeps;
  for (const std::int64_t n :
       file.integers("refinement", "landscape_substeps").value_or(std::vector<std::int64_t>{})) {
    if (n < 1 || n > kMaxSubsteps || n == production ||
        std::find(landscape_substeps_.begin(), landscape_substeps_.end(), n) !=
            landscape_substeps_.end()) {
      throw InputError(file.where("refinement", "landscape_substeps") +
                       fmt::format("'landscape_substeps' must be distinct, in [1, {}] and "
                                   "differ from the experiment's own {} substeps",
                                   kMaxSubsteps, production));
    }
    landscape_substeps_.push_back(static_cast<int>(n));
  }
  if (std::find(landscape_substeps_.begin(), landscape_substeps_.end(), reference_substeps_) ==
      landscape_substeps_.end()) {
    landscape_substeps_.push_back(reference_substeps_);
  }
  std::sort(landscape_substeps_.begin(), landscape_substeps_.end());
}

int StepRefinementStudy::production_substeps() const {
  const LandscapeStudy* l = landscape();
  return (l ? l->base() : base_).task->episode().substeps;
}

std::vector<StudyInput> StepRefinementStudy::inputs() const {
  return {{experiment_path_, experiment_->canonical(), "[refinement]"}};
}

// One point of the study: its ladder on every engine (run_refinement)
Unit StepRefinementStudy::refine_unit(std::size_t index) const {
  Unit u;
  u.key = fmt::format("refine/{}", index);
  u.kind = "refinement";
  double ladder = 0.0;
  for (const int n : settings_.substeps) ladder += n;
  u.expected_cost = static_cast<double>(context_.backends().size()) * ladder *
                    episode_cost(*base_.task, 1) * (1 + settings_.samples);
  u.run = [this, index]() -> std::vector<StoreRows> {
    if (stop_requested()) return {};
    const Eigen::VectorXd& theta = points_[index];
    const EpisodeRunner run = [&](const std::string& backend, int substeps, double eps,
                                  int sample) {
      ProblemRollouts rollouts(
          base_,
          ladder_world(context_.catalog().backends.at(backend).create(base_.settings_for(backend)),
                       eps, index, substeps, sample),
          substeps);
      rollouts.run(theta, StreamKey{0}, true);
      return StudyEpisode{rollouts.trajectory(), rollouts.succeeded()};
    };
    const EpisodeSpec& ep = base_.task->episode();
    const RefinementStudy study =
        run_refinement(context_.backends(), settings_, run, ep.control_period, ep.clearance);
    return refinement_rows(study, index, join_theta(theta));
  };
  return u;
}

std::vector<Unit> StepRefinementStudy::plan_independent() const {
  std::vector<Unit> units;
  for (std::size_t i = 0; i < points_.size(); ++i) units.push_back(refine_unit(i));
  // the value grid at the ladder's steps (the reference step among them)
  if (const LandscapeStudy* l = landscape()) {
    for (const std::string& backend : context_.backends()) {
      for (const int n : landscape_substeps_) {
        units.push_back(
            l->value_grid_unit(backend, n, n == reference_substeps_ ? "reference" : "ladder"));
      }
    }
  }
  return units;
}

long StepRefinementStudy::dependent_count() const {
  return landscape() != nullptr && probe_samples_ > 0
             ? static_cast<long>(context_.backends().size())
             : 0;
}

std::vector<Unit> StepRefinementStudy::plan_dependent(const ResultStore& store) const {
  std::vector<Unit> units;
  if (dependent_count() == 0) return units;
  for (const std::string& backend : context_.backends()) {
    units.push_back(probe_unit(backend, store));
  }
  return units;
}

StudyEntry StepRefinementStudy::entry() {
  StudyEntry e;
  e.name = "refinement";
  e.description =
      "[refinement]: episodes refined over a ladder of physics steps on every engine, the value "
      "grid rerun at a finer reference step, indeterminate points probed";
  std::vector<ParamSpec> keys = {
      text_param("experiment", "", {}, "default: the landscape's"),
      reals_param("substeps", {1, 2, 4, 8, 16, 32, 64, 128, 256}, 1, kMaxSubsteps, 2, 100,
                  "the ladder, increasing"),
      reals_param("landscape_substeps", {}, 1, kMaxSubsteps, 0, 100,
                  "further steps of the value grid (the reference step always)")};
  for (ParamSpec& p : number_keys(256)) keys.push_back(std::move(p));
  e.keys = std::move(keys);
  e.order = 30;
  e.figures_module = "refinement_figures.py";
  e.figures_dir = builtin_figures_dir(PEGLAB_STUDY_SOURCE_DIR);
  e.load = [](SuiteContext& context) -> std::unique_ptr<Study> {
    if (!context.file().has_table("refinement")) return nullptr;
    return std::make_unique<StepRefinementStudy>(context);
  };
  return e;
}

}  // namespace peglab
