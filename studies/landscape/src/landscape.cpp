#include "peglab/studies/landscape.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "peglab/core/errors.hpp"
#include "peglab/experiments/refine.hpp"

namespace peglab {
namespace {

// Named bounds on a landscape's work, checked at load
constexpr long kMaxGridPoints = 100000;      // value grid points (the seed's: 651)
constexpr long kMaxArrowRollouts = 1000000;  // arrow rollouts per engine and learner

const std::vector<std::string> kKeys = {"experiment",     "theta_y",           "theta_theta",
                                        "granularity",    "arrow_granularity", "arrow_rollouts",
                                        "arrow_variance", "arrow_learners"};

std::vector<ParamSpec> number_keys() {
  return {real_param("granularity", 0.2, 1e-3, 100.0, "value grid spacing (Table 1: 0.2)"),
          real_param("arrow_granularity", 0.5, 1e-3, 100.0, "arrow grid spacing"),
          integer_param("arrow_rollouts", 30, 2, 10000, "rollouts per arrow (Table 1)"),
          real_param("arrow_variance", 0.001, 0.0, 1e6,
                     "exploration variance of the arrows (Fig. 5's 0.001)")};
}

double count(double lo, double hi, double step) {
  return std::floor((hi - lo) / step + 1e-9) + 1.0;
}

// a stable number for a learner name, used as the run index of arrow streams
std::uint64_t name_index(const std::string& name) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (char c : name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  return h;
}

}  // namespace

std::vector<double> grid_points(double lo, double hi, double step) {
  std::vector<double> points;
  const long n = std::lround(std::floor((hi - lo) / step + 1e-9));
  for (long i = 0; i <= n; ++i) points.push_back(lo + static_cast<double>(i) * step);
  return points;
}

LandscapeStudy::LandscapeStudy(const SuiteContext& context) : context_(context) {
  const ExperimentFile& file = context.file();
  file.require_leaf("landscape");
  file.require_keys_in("landscape", kKeys);
  experiment_ = context.experiment("landscape", experiment_path_);
  base_ = load_learning_problem(context.catalog(), *experiment_);
  if (base_.initial.size() != 2) {
    throw InputError(file.where("landscape", "experiment") +
                     fmt::format("the landscape needs a learnable policy with two learned "
                                 "parameters; policy '{}' of this experiment learns {}",
                                 base_.policy_name, base_.initial.size()));
  }
  load_ranges();
  load_arrows();
}

void LandscapeStudy::load_ranges() {
  const ExperimentFile& file = context_.file();
  auto range = [&](const char* key, double& lo, double& hi) {
    if (auto r = file.reals("landscape", key)) {
      if (r->size() != 2 || !((*r)[0] < (*r)[1])) {
        throw InputError(file.where("landscape", key) + "'" + key +
                         "' must be [lower, upper] with lower < upper");
      }
      lo = (*r)[0];
      hi = (*r)[1];
    }
  };
  range("theta_y", y_min_, y_max_);
  range("theta_theta", theta_min_, theta_max_);
  const ParamSet p = read_numbers(file, "landscape", number_keys());
  granularity_ = p.real("granularity");
  arrow_granularity_ = p.real("arrow_granularity");
  arrow_rollouts_ = p.integer("arrow_rollouts");
  arrow_variance_ = p.real("arrow_variance");
  // bounded work: a grid this large is a typo (the seed's is 651 points, 1 s a point)
  const double value_points =
      count(y_min_, y_max_, granularity_) * count(theta_min_, theta_max_, granularity_);
  if (value_points > kMaxGridPoints) {
    throw InputError(file.where("landscape", "granularity") +
                     fmt::format("the value grid would have {:.0f} points, more than the {} "
                                 "allowed: widen 'granularity' or narrow the ranges",
                                 value_points, kMaxGridPoints));
  }
  const double arrow_rollouts = count(y_min_, y_max_, arrow_granularity_) *
                                count(theta_min_, theta_max_, arrow_granularity_) * arrow_rollouts_;
  if (arrow_rollouts > kMaxArrowRollouts) {
    throw InputError(file.where("landscape", "arrow_granularity") +
                     fmt::format("the arrows would take {:.0f} rollouts per engine and learner, "
                                 "more than the {} allowed: widen 'arrow_granularity' or lower "
                                 "'arrow_rollouts'",
                                 arrow_rollouts, kMaxArrowRollouts));
  }
}

void LandscapeStudy::load_arrows() {
  const ExperimentFile& file = context_.file();
  const Catalog& catalog = context_.catalog();
  // an empty list: the value grid without arrows
  arrow_learners_ = file.strings("landscape", "arrow_learners", true)
                        .value_or(std::vector<std::string>{base_.learner_name});
  for (const std::string& name : arrow_learners_) {
    if (catalog.learners.find(name) == nullptr) {
      throw InputError(file.where("landscape", "arrow_learners") + "unknown learner '" + name +
                       "'; known learners: " + catalog.learners.known_names());
    }
  }
  require_unique(file, "landscape", "arrow_learners", arrow_learners_);
  // build each arrow's estimator once now, so that a batch it cannot use (FD needs
  // arrow_rollouts >= 2 per parameter) is refused before any run
  for (const std::string& name : arrow_learners_) {
    try {
      const LearningProblem problem = arrow_problem(name);
      (void)problem.learner.make(problem.learner_params,
                                 learner_setup(problem, StreamKey{0, 0, 0, 0}));
    } catch (const InputError& e) {
      throw InputError(file.where("landscape", "arrow_rollouts") +
                       fmt::format("arrow_rollouts = {} for arrow learner '{}': {}",
                                   arrow_rollouts_, name, e.what()));
    }
  }
}

// The learner that estimates one arrow: one batch of arrow_rollouts, at the arrows'
// exploration variance
LearningProblem LandscapeStudy::arrow_problem(const std::string& learner) const {
  LearningProblem problem = with_learner(base_, *experiment_, learner);
  if (problem.learning_policy_params.has("variance")) {
    problem = with_policy_param(problem, "variance", arrow_variance_);
  }
  if (!problem.learner.one_batch) {
    throw InputError("learner '" + learner + "' cannot estimate an update from one batch");
  }
  problem.learner.one_batch(problem.learner_params, arrow_rollouts_);
  return problem;
}

std::size_t LandscapeStudy::grid_size() const { return ys().size() * thetas().size(); }
std::vector<double> LandscapeStudy::ys() const { return grid_points(y_min_, y_max_, granularity_); }
std::vector<double> LandscapeStudy::thetas() const {
  return grid_points(theta_min_, theta_max_, granularity_);
}

std::vector<StudyInput> LandscapeStudy::inputs() const {
  return {{experiment_path_, experiment_->canonical(), "[landscape]"}};
}

Unit LandscapeStudy::value_grid_unit(const std::string& backend, int substeps,
                                     const std::string& role) const {
  Unit u;
  u.key =
      substeps == 0 ? "landscape/" + backend : fmt::format("landscape/{}/{}", backend, substeps);
  u.kind = "landscape";
  u.expected_cost = static_cast<double>(grid_size()) * episode_cost(*base_.task, substeps);
  u.run = [this, backend, substeps, role]() -> std::vector<StoreRows> {
    ProblemRollouts rollouts(base_, &context_.catalog().backends.at(backend), substeps);
    const int used = substeps > 0 ? substeps : base_.task->episode().substeps;
    StoreRows rows("landscape");
    for (double ty : ys()) {
      if (stop_requested()) return {};
      for (double tt : thetas()) {
        const RolloutSample s = rollouts.run(Eigen::Vector2d(ty, tt), StreamKey{0}, true);
        const Trajectory& tr = rollouts.trajectory();
        double deepest = 0.0;
        for (int t = 0; t < tr.steps; ++t) {
          deepest = std::max(deepest, tr.contacts[static_cast<std::size_t>(t)].max_penetration);
        }
        rows.add({{"backend", backend},
                  {"substeps", static_cast<long long>(used)},
                  {"role", role},
                  {"theta_y", ty},
                  {"theta_theta", tt},
                  // a diverged rollout's cost is a partial sum: never a value
                  {"cost", s.diverged ? StoreValue{} : StoreValue{s.cost}},
                  {"success", static_cast<long long>(rollouts.succeeded())},
                  {"diverged", static_cast<long long>(s.diverged)},
                  {"impact_speed", impact_speed(tr)},
                  {"max_penetration", deepest}});
      }
    }
    return {rows};
  };
  return u;
}

Unit LandscapeStudy::arrow_unit(const std::string& backend, const std::string& learner) const {
  Unit u;
  u.key = fmt::format("arrows/{}/{}", backend, learner);
  u.kind = "arrows";
  const std::vector<double> ys = grid_points(y_min_, y_max_, arrow_granularity_);
  const std::vector<double> ts = grid_points(theta_min_, theta_max_, arrow_granularity_);
  u.expected_cost =
      static_cast<double>(ys.size() * ts.size()) * arrow_rollouts_ * episode_cost(*base_.task);
  const std::uint64_t seed = context_.seeds().front();
  u.run = [this, problem = arrow_problem(learner), backend, learner, seed, ys,
           ts]() -> std::vector<StoreRows> {
    ProblemRollouts rollouts(problem, &context_.catalog().backends.at(backend));
    StoreRows rows("arrows");
    std::uint64_t index = 0;
    for (double ty : ys) {
      if (stop_requested()) return {};
      for (double tt : ts) {
        LearnerSetup setup =
            learner_setup(problem, StreamKey{seed, name_index(learner), index, ~std::uint64_t{0}});
        setup.initial = Eigen::Vector2d(ty, tt);
        const std::unique_ptr<Learner> estimator =
            problem.learner.make(problem.learner_params, setup);
        const std::vector<Eigen::VectorXd> thetas = estimator->ask();
        std::vector<RolloutSample> batch;
        for (std::size_t k = 0; k < thetas.size(); ++k) {
          batch.push_back(
              rollouts.run(thetas[k], StreamKey{seed, name_index(learner), index, k}, false));
        }
        const UpdateInfo info = estimator->tell(batch);
        // the arrow: -gradient for a learner that estimates one (the seed's figures draw
        // its direction, not the eta-scaled step), else its update
        Eigen::Vector2d step = Eigen::Vector2d::Zero();
        if (info.gradient.size() > 0) {
          if (info.gradient.size() == 2 && info.gradient.allFinite()) step = -info.gradient;
        } else if (info.updated) {
          step = info.update;
        }
        // used 0: every rollout of the batch diverged, so the arrow is no estimate
        rows.add({{"backend", backend},
                  {"learner", learner},
                  {"theta_y", ty},
                  {"theta_theta", tt},
                  {"step_y", step[0]},
                  {"step_theta", step[1]},
                  {"used", static_cast<long long>(info.used)},
                  {"excluded", static_cast<long long>(info.excluded)}});
        ++index;
      }
    }
    return {rows};
  };
  return u;
}

std::vector<Unit> LandscapeStudy::plan_independent() const {
  std::vector<Unit> units;
  for (const std::string& backend : context_.backends()) {
    units.push_back(value_grid_unit(backend, 0, "production"));
    for (const std::string& learner : arrow_learners_)
      units.push_back(arrow_unit(backend, learner));
  }
  return units;
}

StudyEntry LandscapeStudy::entry() {
  StudyEntry e;
  e.name = "landscape";
  e.description =
      "[landscape]: the noise-free cost over a grid of two learned parameters, and each arrow "
      "learner's update at arrow roots (Figs. 2-4)";
  std::vector<ParamSpec> keys = {
      text_param("experiment", "", {}, "a learnable policy with two learned parameters"),
      reals_param("theta_y", {-2.0, 4.0}, -1e6, 1e6, 2, 2, "the first parameter's range"),
      reals_param("theta_theta", {-2.0, 2.0}, -1e6, 1e6, 2, 2, "the second parameter's range")};
  for (ParamSpec& p : number_keys()) keys.push_back(std::move(p));
  keys.push_back(texts_param("arrow_learners", {}, {}, 0, 100, "default: the file's learner"));
  e.keys = std::move(keys);
  e.order = 20;
  e.figures_module = "landscape_figures.py";
  e.figures_dir = builtin_figures_dir(PEGLAB_STUDY_SOURCE_DIR);
  e.load = [](SuiteContext& context) -> std::unique_ptr<Study> {
    if (!context.file().has_table("landscape")) return nullptr;
    return std::make_unique<LandscapeStudy>(context);
  };
  return e;
}

}  // namespace peglab
