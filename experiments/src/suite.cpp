#include "peglab/experiments/suite.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "distributed_suite.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/core/scene_recorder.hpp"
#include "peglab/core/thread_annotations.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/experiments/learning.hpp"
#include "peglab/experiments/process.hpp"
#include "peglab/experiments/refine.hpp"
#include "peglab/experiments/render.hpp"
#include "peglab/experiments/report.hpp"
#include "peglab/experiments/robustness.hpp"
#include "peglab/experiments/store.hpp"
#include "peglab/plugin/loader.hpp"
#include "suite_plan.hpp"

namespace peglab {
namespace suite_detail {

namespace fs = std::filesystem;

// ---- the suite file ------------------------------------------------------------------

std::string read_text(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, not a suite file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the suite file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> grid_keys(const ExperimentFile& f, const std::string& table,
                                   const std::string& key, std::vector<std::string> fallback) {
  return f.strings(table, key).value_or(std::move(fallback));
}

LearningProblem arrow_problem(const LandscapeSpec& l, const std::string& learner);

// Named bounds on a landscape's work, checked at load
constexpr long kMaxGridPoints = 100000;      // value grid points (the seed's: 651)
constexpr long kMaxArrowRollouts = 1000000;  // arrow rollouts per engine and learner

// A list of names or seeds given twice would run (and store) the same unit twice
template <class T>
void require_unique(const ExperimentFile& file, const std::string& table, const std::string& key,
                    const std::vector<T>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (values[i] == values[j]) {
        throw InputError(
            fmt::format("{}'{}' lists {} twice", file.where(table, key), key, values[i]));
      }
    }
  }
}

// The learners, seeds and max_iterations keys of [sensitivity] and [dimensions]
RerunSettings load_rerun_settings(const Catalog& catalog, const ExperimentFile& file,
                                  const std::string& table) {
  RerunSettings r;
  r.learners = file.strings(table, "learners").value_or(std::vector<std::string>{});
  for (const std::string& l : r.learners) {
    if (catalog.learners.find(l) == nullptr) {
      throw InputError(file.where(table, "learners") + "unknown learner '" + l +
                       "'; known learners: " + catalog.learners.known_names());
    }
  }
  require_unique(file, table, "learners", r.learners);
  for (const std::int64_t s : file.integers(table, "seeds").value_or(std::vector<std::int64_t>{})) {
    if (s < 0) throw InputError(file.where(table, "seeds") + "seeds must be >= 0");
    r.seeds.push_back(static_cast<std::uint64_t>(s));
  }
  require_unique(file, table, "seeds", r.seeds);
  if (auto n = file.integer(table, "max_iterations")) {
    if (*n < 1 || *n > 1000000) {
      throw InputError(file.where(table, "max_iterations") +
                       "'max_iterations' must be in [1, 1000000]");
    }
    r.max_iterations = static_cast<int>(*n);
  }
  return r;
}

// [dimensions] (seed section 6, "could not learn higher-dimensional parameters"): one
// DMP group's learning runs again with `bases` basis functions per learned DOF and with
// each set of learned DOFs in `dofs`. Each cell reloads the group's experiment file and
// applies the group's sets, the section's sets, then policy.basis_count and
// experiment.learned_dofs, so an error in a cell names the assignment that made it.
void load_dimensions(const Catalog& catalog, const ExperimentFile& file, SuiteSpec& spec) {
  const auto name = file.string("dimensions", "group");
  if (!name) {
    throw InputError(file.where("dimensions", "") +
                     "[dimensions] needs 'group', the DMP learning group to run again");
  }
  const auto g = std::find_if(spec.groups.begin(), spec.groups.end(),
                              [&](const LearningGroup& l) { return l.name == *name; });
  if (g == spec.groups.end()) {
    throw InputError(file.where("dimensions", "group") + "no [learning." + *name +
                     "] in this suite");
  }
  if (g->base.policy_name != "dmp") {
    throw InputError(file.where("dimensions", "group") + "[learning." + *name + "] learns a " +
                     g->base.policy_name +
                     " policy: [dimensions] varies a DMP's basis functions and learned DOFs");
  }
  const auto bases = file.integers("dimensions", "bases");
  if (!bases || bases->empty()) {
    throw InputError(file.where("dimensions", bases ? "bases" : "") +
                     "'bases' must list the numbers of basis functions per learned DOF, e.g. "
                     "bases = [1, 3, 5, 10]");
  }
  for (const std::int64_t p : *bases) {
    if (p < 1 || p > 100) {
      throw InputError(file.where("dimensions", "bases") +
                       fmt::format("{} basis functions: each must be in [1, 100]", p));
    }
  }
  require_unique(file, "dimensions", "bases", *bases);
  const std::vector<std::vector<std::string>> dof_sets =
      file.string_rows("dimensions", "dofs")
          .value_or(std::vector<std::vector<std::string>>{
              g->base.policy_params.texts("learned_dofs")});
  for (std::size_t i = 0; i < dof_sets.size(); ++i) {
    if (std::find(dof_sets.begin(), dof_sets.begin() + static_cast<std::ptrdiff_t>(i),
                  dof_sets[i]) != dof_sets.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw InputError(file.where("dimensions", "dofs") + "'dofs' lists one set of DOFs twice");
    }
  }
  spec.dimension_runs = load_rerun_settings(catalog, file, "dimensions");
  const std::vector<std::string>& learners = spec.dimension_runs.learners_of(*g);
  // "table.key=value" changes of the group's experiment for these runs only
  const std::vector<std::string> sets =
      file.strings("dimensions", "sets").value_or(std::vector<std::string>{});
  const std::string at = file.where("dimensions", "");  // "<suite file>:<line>: "
  const std::string origin = at.substr(0, at.size() - 2);
  for (const std::int64_t p : *bases) {
    for (const std::vector<std::string>& dofs : dof_sets) {
      DimensionCell cell;
      cell.bases = static_cast<int>(p);
      cell.dofs = dofs;
      cell.group.name = g->name;
      cell.group.experiment_path = g->experiment_path;
      cell.group.learners = learners;
      cell.group.sets = g->sets;
      cell.group.sets.insert(cell.group.sets.end(), sets.begin(), sets.end());
      std::string list;
      for (const std::string& d : dofs) list += (list.empty() ? "\"" : ", \"") + d + "\"";
      cell.group.sets.push_back(fmt::format("policy.basis_count={}", p));
      cell.group.sets.push_back("policy.learned_dofs=[" + list + "]");
      cell.group.experiment =
          std::make_shared<ExperimentFile>(ExperimentFile::load(g->experiment_path));
      for (const std::string& assignment : cell.group.sets) {
        cell.group.experiment->set(assignment, origin + ": [dimensions] cell '" + assignment + "'");
      }
      cell.group.base = load_learning_problem(catalog, *cell.group.experiment);
      cell.group.base.max_iterations = spec.dimension_runs.max_iterations > 0
                                           ? spec.dimension_runs.max_iterations
                                           : g->base.max_iterations;
      spec.dimension_cells.push_back(std::move(cell));
    }
  }
}

SuiteSpec load_suite(const Catalog& catalog, const std::string& path) {
  SuiteSpec spec;
  spec.path = path;
  spec.text = read_text(path);
  const ExperimentFile file = ExperimentFile::parse(spec.text, path);
  const fs::path folder = fs::path(path).parent_path();
  file.require_subtables_in("", {"suite", "learning", "landscape", "refinement", "filmstrip",
                                 "robustness", "stability", "sensitivity", "dimensions"});
  file.require_keys_in("", {});
  file.require_keys_in("learning", {});
  for (const char* table :
       {"suite", "landscape", "filmstrip", "refinement", "sensitivity", "dimensions"}) {
    file.require_leaf(table);
  }
  file.require_keys_in("suite", {"description", "backends", "seeds", "plugins"});
  file.require_keys_in("landscape",
                       {"experiment", "theta_y", "theta_theta", "granularity", "arrow_granularity",
                        "arrow_rollouts", "arrow_variance", "arrow_learners"});
  file.require_keys_in("filmstrip", {"group", "frames"});
  file.require_keys_in("sensitivity", {"groups", "initial", "learners", "seeds", "max_iterations"});
  file.require_keys_in("dimensions",
                       {"group", "bases", "dofs", "learners", "seeds", "max_iterations", "sets"});
  file.require_keys_in("refinement",
                       {"experiment", "substeps", "points", "tolerance", "perturb", "samples",
                        "reference_substeps", "landscape_substeps", "probe_samples"});
  spec.description = file.string("suite", "description").value_or("");

  std::vector<std::string> all_built;
  for (const BackendEntry& b : catalog.backends.entries()) {
    if (b.built) all_built.push_back(b.name);
  }
  spec.backends = grid_keys(file, "suite", "backends", all_built);
  for (const std::string& b : spec.backends) {
    const BackendEntry* e = catalog.backends.find(b);
    if (e == nullptr) {
      throw InputError(file.where("suite", "backends") + "unknown backend '" + b +
                       "'; known backends: " + catalog.backends.known_names());
    }
    if (!e->built) {
      throw InputError(file.where("suite", "backends") + "backend '" + b +
                       "' was not built into this peglab: " + e->missing_hint);
    }
  }
  require_unique(file, "suite", "backends", spec.backends);
  for (std::int64_t s : file.integers("suite", "seeds").value_or(std::vector<std::int64_t>{1})) {
    if (s < 0) throw InputError(file.where("suite", "seeds") + "seeds must be >= 0");
    spec.seeds.push_back(static_cast<std::uint64_t>(s));
  }
  require_unique(file, "suite", "seeds", spec.seeds);

  auto load_experiment = [&](const std::string& table, std::string& resolved) {
    const auto rel = file.string(table, "experiment");
    if (!rel) throw InputError(file.where(table, "") + "[" + table + "] needs 'experiment'");
    resolved = (folder / *rel).lexically_normal().string();
    return std::make_shared<ExperimentFile>(ExperimentFile::load(resolved));
  };

  for (const std::string& name : file.subtables("learning")) {
    const std::string table = "learning." + name;
    file.require_leaf(table);
    file.require_keys_in(table, {"experiment", "learners", "max_iterations", "sets"});
    // the name is part of file names (fig5_<group>.png)
    if (name.find_first_not_of(
            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
        std::string::npos) {
      throw InputError(file.where(table, "") +
                       "a learning group's name may hold only letters, "
                       "digits, '_' and '-': [" +
                       table + "]");
    }
    LearningGroup g;
    g.name = name;
    g.experiment = load_experiment(table, g.experiment_path);
    // "table.key=value" changes of the experiment file for this group only (an ablation)
    g.sets = file.strings(table, "sets").value_or(std::vector<std::string>{});
    for (const std::string& assignment : g.sets) {
      const std::string at = file.where(table, "sets");  // "<suite file>:<line>: "
      g.experiment->set(assignment,
                        at.substr(0, at.size() - 2) + ": " + table + ".sets '" + assignment + "'");
    }
    g.base = load_learning_problem(catalog, *g.experiment);
    if (auto n = file.integer(table, "max_iterations")) {  // a budget for this suite only
      if (*n < 1 || *n > 1000000) {
        throw InputError(file.where(table, "max_iterations") +
                         "'max_iterations' must be in [1, 1000000]");
      }
      g.base.max_iterations = static_cast<int>(*n);
    }
    g.learners = grid_keys(file, table, "learners", {g.base.learner_name});
    for (const std::string& l : g.learners) {
      if (catalog.learners.find(l) == nullptr) {
        throw InputError(file.where(table, "learners") + "unknown learner '" + l +
                         "'; known learners: " + catalog.learners.known_names());
      }
    }
    require_unique(file, table, "learners", g.learners);
    spec.groups.push_back(std::move(g));
  }

  if (file.has_table("landscape")) {
    LandscapeSpec& l = spec.landscape;
    l.enabled = true;
    l.experiment = load_experiment("landscape", l.experiment_path);
    l.base = load_learning_problem(catalog, *l.experiment);
    if (l.base.policy_name != "dmp" || l.base.initial.size() != 2) {
      throw InputError(file.where("landscape", "experiment") +
                       "the landscape needs a DMP experiment with two learned parameters");
    }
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
    range("theta_y", l.y_min, l.y_max);
    range("theta_theta", l.theta_min, l.theta_max);
    ParamSet p("[landscape]",
               {real_param("granularity", 0.2, 1e-3, 100.0, "value grid spacing (Table 1: 0.2)"),
                real_param("arrow_granularity", 0.5, 1e-3, 100.0, "arrow grid spacing"),
                integer_param("arrow_rollouts", 30, 2, 10000, "rollouts per arrow (Table 1)"),
                real_param("arrow_variance", 0.001, 0.0, 1e6,
                           "exploration variance of the arrows (Fig. 5's 0.001)")});
    // numbers only: apply() refuses the string and array keys, so pass a filtered copy
    for (const char* key :
         {"granularity", "arrow_granularity", "arrow_rollouts", "arrow_variance"}) {
      if (auto v = file.reals("landscape", key)) {
        if (v->size() != 1) throw InputError(file.where("landscape", key) + "expected a number");
        try {
          p.set(key, v->front());
        } catch (const InputError& e) {
          throw InputError(file.where("landscape", key) + e.what());
        }
      }
    }
    l.granularity = p.real("granularity");
    l.arrow_granularity = p.real("arrow_granularity");
    l.arrow_rollouts = p.integer("arrow_rollouts");
    l.arrow_variance = p.real("arrow_variance");
    // bounded work: a grid this large is a typo (the seed's is 651 points, 1 s a point)
    const auto count = [](double lo, double hi, double step) {
      return std::floor((hi - lo) / step + 1e-9) + 1.0;
    };
    const double value_points =
        count(l.y_min, l.y_max, l.granularity) * count(l.theta_min, l.theta_max, l.granularity);
    if (value_points > kMaxGridPoints) {
      throw InputError(file.where("landscape", "granularity") +
                       fmt::format("the value grid would have {:.0f} points, more than the {} "
                                   "allowed: widen 'granularity' or narrow the ranges",
                                   value_points, kMaxGridPoints));
    }
    const double arrow_rollouts = count(l.y_min, l.y_max, l.arrow_granularity) *
                                  count(l.theta_min, l.theta_max, l.arrow_granularity) *
                                  l.arrow_rollouts;
    if (arrow_rollouts > kMaxArrowRollouts) {
      throw InputError(file.where("landscape", "arrow_granularity") +
                       fmt::format("the arrows would take {:.0f} rollouts per engine and learner, "
                                   "more than the {} allowed: widen 'arrow_granularity' or lower "
                                   "'arrow_rollouts'",
                                   arrow_rollouts, kMaxArrowRollouts));
    }
    // an empty list: the value grid without arrows
    l.arrow_learners = file.strings("landscape", "arrow_learners", true).value_or(l.arrow_learners);
    for (const std::string& name : l.arrow_learners) {
      if (catalog.learners.find(name) == nullptr) {
        throw InputError(file.where("landscape", "arrow_learners") + "unknown learner '" + name +
                         "'; known learners: " + catalog.learners.known_names());
      }
    }
    require_unique(file, "landscape", "arrow_learners", l.arrow_learners);
    // build each arrow's estimator once now, so that a batch it cannot use (FD needs
    // arrow_rollouts >= 2 per parameter) is refused before any run
    for (const std::string& name : l.arrow_learners) {
      try {
        const LearningProblem problem = arrow_problem(l, name);
        (void)problem.learner.make(problem.learner_params,
                                   learner_setup(problem, StreamKey{0, 0, 0, 0}));
      } catch (const InputError& e) {
        throw InputError(file.where("landscape", "arrow_rollouts") +
                         fmt::format("arrow_rollouts = {} for arrow learner '{}': {}",
                                     l.arrow_rollouts, name, e.what()));
      }
    }
  }
  if (file.has_table("refinement")) {
    RefinementSpec& r = spec.refinement;
    r.enabled = true;
    if (file.string("refinement", "experiment")) {
      r.experiment = load_experiment("refinement", r.experiment_path);
      r.base = load_learning_problem(catalog, *r.experiment);
    } else if (spec.landscape.enabled) {
      r.experiment_path = spec.landscape.experiment_path;
      r.experiment = spec.landscape.experiment;
      r.base = spec.landscape.base;
    } else {
      throw InputError(
          file.where("refinement", "") +
          "[refinement] needs 'experiment' (or a [landscape] whose experiment it uses)");
    }
    if (auto ladder = file.integers("refinement", "substeps")) {
      r.settings.substeps.clear();
      for (std::int64_t n : *ladder) {
        if (n < 1 || n > 100000 ||
            (!r.settings.substeps.empty() && n <= r.settings.substeps.back())) {
          throw InputError(file.where("refinement", "substeps") +
                           "'substeps' must increase, each in [1, 100000]");
        }
        r.settings.substeps.push_back(static_cast<int>(n));
      }
      if (r.settings.substeps.size() < 2) {
        throw InputError(file.where("refinement", "substeps") +
                         "'substeps' needs two or more steps");
      }
    }
    ParamSet p("[refinement]",
               {real_param("tolerance", 0.01, 1e-9, 1e3,
                           "deviation from the finest run that counts as converged [m, rad]"),
                real_param("perturb", 1e-6, 0.0, 1.0, "size of the start perturbations [m, rad]"),
                integer_param("samples", 4, 0, 1000, "perturbed reruns per step of a point"),
                integer_param("reference_substeps", r.settings.substeps.back(), 1, 100000,
                              "substeps of the reference step"),
                integer_param("probe_samples", 4, 0, 1000,
                              "perturbed reruns of landscape points near a change")});
    for (const char* key :
         {"tolerance", "perturb", "samples", "reference_substeps", "probe_samples"}) {
      if (auto v = file.reals("refinement", key)) {
        if (v->size() != 1) throw InputError(file.where("refinement", key) + "expected a number");
        try {
          p.set(key, v->front());
        } catch (const InputError& e) {
          throw InputError(file.where("refinement", key) + e.what());
        }
      }
    }
    r.settings.tolerance = p.real("tolerance");
    r.settings.perturbation = p.real("perturb");
    r.settings.samples = r.settings.perturbation > 0.0 ? p.integer("samples") : 0;
    r.settings.jobs = 1;  // the suite runs whole units in parallel
    r.reference_substeps = p.integer("reference_substeps");
    r.probe_samples = r.settings.perturbation > 0.0 ? p.integer("probe_samples") : 0;
    const int production = r.base.task->episode().substeps;
    if (r.reference_substeps == production) {
      throw InputError(file.where("refinement", "reference_substeps") +
                       fmt::format("the reference step must differ from the experiment's own "
                                   "({} substeps)",
                                   production));
    }
    for (const std::int64_t n :
         file.integers("refinement", "landscape_substeps").value_or(std::vector<std::int64_t>{})) {
      if (n < 1 || n > 100000 || n == production ||
          std::find(r.landscape_substeps.begin(), r.landscape_substeps.end(), n) !=
              r.landscape_substeps.end()) {
        throw InputError(file.where("refinement", "landscape_substeps") +
                         fmt::format("'landscape_substeps' must be distinct, in [1, 100000] and "
                                     "differ from the experiment's own {} substeps",
                                     production));
      }
      r.landscape_substeps.push_back(static_cast<int>(n));
    }
    if (std::find(r.landscape_substeps.begin(), r.landscape_substeps.end(), r.reference_substeps) ==
        r.landscape_substeps.end()) {
      r.landscape_substeps.push_back(r.reference_substeps);
    }
    std::sort(r.landscape_substeps.begin(), r.landscape_substeps.end());
    const auto width = static_cast<std::size_t>(r.base.initial.size());
    if (auto rows = file.real_rows("refinement", "points", width)) {
      for (const std::vector<double>& row : *rows) {
        r.points.push_back(Eigen::Map<const Eigen::VectorXd>(row.data(), row.size()));
      }
    }
  }
  // seed section 6: [robustness] (pushes; any kind) and [stability] (execution noise)
  for (const char* table : {"robustness", "stability"}) {
    const bool noise_only = std::string(table) == "stability";
    if (noise_only && file.has_key(table, "kind") && file.string(table, "kind") != "noise") {
      throw InputError(file.where(table, "kind") +
                       "[stability] is execution noise: kind must be \"noise\" (or left out); "
                       "pushes go in [robustness]");
    }
    const auto pushes =
        load_disturbance_spec(file, table, {"groups"}, noise_only ? "noise" : "impulse");
    if (!pushes) continue;
    DisturbanceStudy study;
    study.table = table;
    study.pushes = *pushes;
    std::vector<std::string> all;
    for (const LearningGroup& g : spec.groups) all.push_back(g.name);
    study.groups = file.strings(table, "groups").value_or(all);
    for (const std::string& name : study.groups) {
      if (std::find(all.begin(), all.end(), name) == all.end()) {
        throw InputError(file.where(table, "groups") + "no [learning." + name + "] in this suite");
      }
    }
    require_unique(file, table, "groups", study.groups);
    spec.disturbance_studies.push_back(std::move(study));
  }
  if (file.has_table("sensitivity")) {
    // seed section 6, "very sensitive to the initial parameters": each group's learning
    // runs (every engine, learner and seed) again from each initial theta
    spec.sensitivity = true;
    std::vector<std::string> all;
    for (const LearningGroup& g : spec.groups) all.push_back(g.name);
    spec.sensitivity_groups = file.strings("sensitivity", "groups").value_or(all);
    if (spec.sensitivity_groups.empty()) {
      throw InputError(file.where("sensitivity", "groups") + "'groups' names no group");
    }
    require_unique(file, "sensitivity", "groups", spec.sensitivity_groups);
    std::size_t width = 0;
    for (const std::string& name : spec.sensitivity_groups) {
      const auto g = std::find_if(spec.groups.begin(), spec.groups.end(),
                                  [&](const LearningGroup& l) { return l.name == name; });
      if (g == spec.groups.end()) {
        throw InputError(file.where("sensitivity", "groups") + "no [learning." + name +
                         "] in this suite");
      }
      const auto w = static_cast<std::size_t>(g->base.initial.size());
      if (width != 0 && w != width) {
        throw InputError(file.where("sensitivity", "groups") +
                         fmt::format("the groups learn {} and {} parameters: 'initial' holds "
                                     "vectors of one length, so list groups of one policy",
                                     width, w));
      }
      width = w;
    }
    const auto rows = file.real_rows("sensitivity", "initial", width);
    if (!rows || rows->empty()) {
      throw InputError(file.where("sensitivity", rows ? "initial" : "") +
                       fmt::format("'initial' must list the initial parameter vectors (each of "
                                   "{} numbers), e.g. initial = [[0.0, 0.0], [1.0, 0.0]]",
                                   width));
    }
    spec.sensitivity_runs = load_rerun_settings(catalog, file, "sensitivity");
    constexpr std::size_t kMaxInitialPoints = 1000;
    if (rows->size() > kMaxInitialPoints) {
      throw InputError(
          file.where("sensitivity", "initial") +
          fmt::format("{} initial vectors: at most {}", rows->size(), kMaxInitialPoints));
    }
    for (const std::vector<double>& row : *rows) {
      spec.initial_points.push_back(Eigen::Map<const Eigen::VectorXd>(row.data(), row.size()));
    }
  }
  if (file.has_table("dimensions")) load_dimensions(catalog, file, spec);
  // Fig. 1 draws one moving body (the actuated one) among the fixed ones, so by default the
  // first group whose task tracks no other body; a named group tracking more is refused
  const auto one_moving_body = [](const LearningGroup& g) {
    return g.base.task->tracked_bodies().empty();
  };
  const auto first_drawable = std::find_if(spec.groups.begin(), spec.groups.end(), one_moving_body);
  spec.filmstrip_group =
      file.string("filmstrip", "group")
          .value_or(first_drawable == spec.groups.end() ? "" : first_drawable->name);
  if (auto frames = file.integer("filmstrip", "frames")) {
    if (*frames < 2 || *frames > 100) {
      throw InputError(file.where("filmstrip", "frames") + "'frames' must be in [2, 100]");
    }
    spec.filmstrip_frames = static_cast<int>(*frames);
  }
  if (!spec.filmstrip_group.empty() &&
      std::none_of(spec.groups.begin(), spec.groups.end(),
                   [&](const LearningGroup& g) { return g.name == spec.filmstrip_group; })) {
    throw InputError(file.where("filmstrip", "group") + "no [learning." + spec.filmstrip_group +
                     "] in this suite");
  }
  for (const LearningGroup& g : spec.groups) {
    if (g.name == spec.filmstrip_group && !one_moving_body(g)) {
      throw InputError(file.where("filmstrip", "group") + "[learning." + g.name + "]'s task '" +
                       g.base.task_name +
                       "' tracks bodies besides the actuated one; the "
                       "filmstrip draws one moving body: name another group");
    }
  }
  spec.inputs.emplace_back("the suite file '" + path + "'", file.canonical());
  spec.plugins = catalog.plugins;
  for (const LearningGroup& g : spec.groups) {
    spec.inputs.emplace_back("'" + g.experiment_path + "' (named by [learning." + g.name + "])",
                             g.experiment->canonical());
  }
  if (spec.landscape.enabled) {
    spec.inputs.emplace_back("'" + spec.landscape.experiment_path + "' (named by [landscape])",
                             spec.landscape.experiment->canonical());
  }
  if (spec.refinement.enabled) {
    spec.inputs.emplace_back("'" + spec.refinement.experiment_path + "' (named by [refinement])",
                             spec.refinement.experiment->canonical());
  }
  return spec;
}

// The controlled body's name (BodyDef::name), for the report's wording
std::string controlled_body_name(const Task& task) {
  SceneRecorder recorder;
  const BodyId id = task.build(recorder);
  return recorder.bodies[id.index].name;
}

// Half the longest side of the controlled body: its reach when it turns.
double controlled_half_length(const Task& task) {
  SceneRecorder recorder;
  const BodyId id = task.build(recorder);
  const BoxShape& shape = recorder.bodies[id.index].shape;
  return std::max(shape.half_width, shape.half_height);
}

// ---- units of work -------------------------------------------------------------------

std::atomic<bool> g_stop{false};
extern "C" void request_stop(int) { g_stop.store(true); }

std::string join_theta(const Eigen::VectorXd& theta) {
  std::string out;
  for (Eigen::Index i = 0; i < theta.size(); ++i)
    out += fmt::format("{}{}", i ? ";" : "", theta[i]);
  return out;
}

Eigen::VectorXd split_theta(const std::string& text) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ';')) values.push_back(std::stod(part));
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

// grid points lo, lo + step, ... up to hi (inclusive within rounding), computed from the
// index so every engine and every run sees bit-identical coordinates
std::vector<double> grid(double lo, double hi, double step) {
  std::vector<double> points;
  const long n = std::lround(std::floor((hi - lo) / step + 1e-9));
  for (long i = 0; i <= n; ++i) points.push_back(lo + static_cast<double>(i) * step);
  return points;
}

// a stable number for a learner name, used as the run index of arrow streams
std::uint64_t name_index(const std::string& name) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (char c : name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  return h;
}

// A group's learning problem on one engine, with one learner and seed
LearningProblem run_problem(const Catalog& catalog, const LearningGroup& g,
                            const std::string& backend, const std::string& learner,
                            std::uint64_t seed) {
  LearningProblem problem = with_learner(g.base, *g.experiment, learner);
  problem.backend_name = backend;
  problem.backend = &catalog.backends.at(backend);
  problem.backend_settings = problem.settings_for(backend);
  problem.seed = seed;
  problem.jobs = 1;  // the suite runs whole runs in parallel instead
  return problem;
}

Unit learning_unit(const Catalog& catalog, const LearningGroup& g, const std::string& backend,
                   const std::string& learner, std::uint64_t seed) {
  Unit u;
  u.key = fmt::format("learn/{}/{}/{}/{}", g.name, backend, learner, seed);
  u.kind = "learning";
  LearningProblem problem = run_problem(catalog, g, backend, learner, seed);
  u.run = [problem = std::move(problem), key = u.key, group = g.name]() -> std::vector<StoreRows> {
    const LearningResult r = run_learning(problem, {}, &g_stop);
    if (r.stopped) return {};
    StoreRows iterations{"learning_iterations", {}};
    for (const IterationRecord& rec : r.records) {
      iterations.rows.push_back(
          {key, group, problem.policy_name, problem.backend_name, problem.learner_name,
           static_cast<long long>(problem.seed), static_cast<long long>(rec.iteration),
           static_cast<long long>(rec.rollouts), rec.batch_mean_cost, rec.noise_free_cost,
           static_cast<long long>(rec.success), static_cast<long long>(rec.excluded)});
    }
    const IterationRecord& last = r.records.back();
    const IterationRecord* first = r.first_success();
    StoreRows run{"learning_runs",
                  {{key, group, problem.policy_name, problem.backend_name, problem.learner_name,
                    static_cast<long long>(problem.seed), static_cast<long long>(r.learned),
                    first ? StoreValue{static_cast<long long>(first->rollouts)} : StoreValue{},
                    static_cast<long long>(last.iteration), last.noise_free_cost,
                    // the learned policy (the first that succeeded) is what transfer and the
                    // filmstrip run; with the default stop rule it is also the last theta
                    join_theta(first ? first->theta : last.theta)}}};
    return {iterations, run};
  };
  return u;
}

// Seed section 6: a group's learning run again, from the index-th [sensitivity] initial
// theta. The random streams are the learning run's (seed, run 0): at the experiment's own
// initial theta the two runs are the same run, and between initial thetas the noise is
// paired (common random numbers).
Unit sensitivity_unit(const Catalog& catalog, const SuiteSpec& spec, const LearningGroup& g,
                      const std::string& backend, const std::string& learner, std::uint64_t seed,
                      std::size_t index) {
  Unit u;
  u.key = fmt::format("sensitivity/{}/{}/{}/{}/{}", g.name, index, backend, learner, seed);
  u.kind = "sensitivity";
  LearningProblem problem = run_problem(catalog, g, backend, learner, seed);
  problem.initial = spec.initial_points[index];
  if (spec.sensitivity_runs.max_iterations > 0) {
    problem.max_iterations = spec.sensitivity_runs.max_iterations;
  }
  u.run = [problem = std::move(problem), key = u.key, group = g.name,
           index]() -> std::vector<StoreRows> {
    const LearningResult r = run_learning(problem, {}, &g_stop);
    if (r.stopped) return {};
    const IterationRecord& last = r.records.back();
    const IterationRecord* first = r.first_success();
    return {StoreRows{"sensitivity",
                      {{key, group, problem.policy_name, problem.backend_name, problem.learner_name,
                        static_cast<long long>(problem.seed), static_cast<long long>(index),
                        join_theta(problem.initial), static_cast<long long>(r.learned),
                        first ? StoreValue{static_cast<long long>(first->rollouts)} : StoreValue{},
                        static_cast<long long>(last.iteration), last.noise_free_cost}}}};
  };
  return u;
}

// Seed section 6: a [dimensions] cell's learning run. The streams are those of the
// learning run with this seed: at the group's own bases and DOFs it is the learning run.
Unit dimension_unit(const Catalog& catalog, const DimensionCell& cell, const std::string& backend,
                    const std::string& learner, std::uint64_t seed) {
  Unit u;
  std::string dofs;
  for (const std::string& d : cell.dofs) dofs += (dofs.empty() ? "" : "+") + d;
  u.key = fmt::format("dimensions/{}/{}/{}/{}/{}/{}", cell.group.name, cell.bases, dofs, backend,
                      learner, seed);
  u.kind = "dimensions";
  LearningProblem problem = run_problem(catalog, cell.group, backend, learner, seed);
  u.run = [problem = std::move(problem), key = u.key, group = cell.group.name, bases = cell.bases,
           dofs]() -> std::vector<StoreRows> {
    const LearningResult r = run_learning(problem, {}, &g_stop);
    if (r.stopped) return {};
    const IterationRecord& last = r.records.back();
    const IterationRecord* first = r.first_success();
    return {StoreRows{
        "dimensions",
        {{key, group, problem.backend_name, problem.learner_name,
          static_cast<long long>(problem.seed), static_cast<long long>(bases), dofs,
          static_cast<long long>(problem.initial.size()), static_cast<long long>(r.learned),
          first ? StoreValue{static_cast<long long>(first->rollouts)} : StoreValue{},
          static_cast<long long>(last.iteration), last.noise_free_cost}}}};
  };
  return u;
}

// The noise-free value grid on one engine, at the experiment's own step (substeps 0,
// role "production") or at another (role "reference").
Unit landscape_unit(const Catalog& catalog, const LandscapeSpec& l, const std::string& backend,
                    int substeps, const std::string& role) {
  Unit u;
  u.key =
      substeps == 0 ? "landscape/" + backend : fmt::format("landscape/{}/{}", backend, substeps);
  u.kind = "landscape";
  u.run = [&l, &catalog, backend, substeps, role]() -> std::vector<StoreRows> {
    ProblemRollouts rollouts(l.base, &catalog.backends.at(backend), substeps);
    const int used = substeps > 0 ? substeps : l.base.task->episode().substeps;
    StoreRows rows{"landscape", {}};
    for (double ty : grid(l.y_min, l.y_max, l.granularity)) {
      if (g_stop.load()) return {};
      for (double tt : grid(l.theta_min, l.theta_max, l.granularity)) {
        Eigen::Vector2d theta(ty, tt);
        const RolloutSample s = rollouts.run(theta, StreamKey{0}, true);
        const Trajectory& tr = rollouts.trajectory();
        double deepest = 0.0;
        for (int t = 0; t < tr.steps; ++t) {
          deepest = std::max(deepest, tr.contacts[static_cast<std::size_t>(t)].max_penetration);
        }
        rows.rows.push_back({backend, static_cast<long long>(used), role, ty, tt,
                             // a diverged rollout's cost is a partial sum: never a value
                             s.diverged ? StoreValue{} : StoreValue{s.cost},
                             static_cast<long long>(rollouts.succeeded()),
                             static_cast<long long>(s.diverged), impact_speed(tr), deepest});
      }
    }
    return {rows};
  };
  return u;
}

// The learner that estimates one arrow: one batch of arrow_rollouts (FD spreads them
// over random directions)
LearningProblem arrow_problem(const LandscapeSpec& l, const std::string& learner) {
  LearningProblem problem =
      with_policy_param(with_learner(l.base, *l.experiment, learner), "variance", l.arrow_variance);
  if (!problem.learner.one_batch) {
    throw InputError("learner '" + learner + "' cannot estimate an update from one batch");
  }
  problem.learner.one_batch(problem.learner_params, l.arrow_rollouts);
  return problem;
}

Unit arrow_unit(const Catalog& catalog, const LandscapeSpec& l, const std::string& backend,
                const std::string& learner, std::uint64_t seed) {
  Unit u;
  u.key = fmt::format("arrows/{}/{}", backend, learner);
  u.kind = "arrows";
  LearningProblem problem = arrow_problem(l, learner);
  u.run = [&catalog, &l, problem = std::move(problem), backend, learner,
           seed]() -> std::vector<StoreRows> {
    ProblemRollouts rollouts(problem, &catalog.backends.at(backend));
    StoreRows rows{"arrows", {}};
    std::uint64_t index = 0;
    for (double ty : grid(l.y_min, l.y_max, l.arrow_granularity)) {
      if (g_stop.load()) return {};
      for (double tt : grid(l.theta_min, l.theta_max, l.arrow_granularity)) {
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
        // the arrow: -gradient for a learner that estimates one (FD, REINFORCE; the seed's
        // figures draw its direction, not the eta-scaled step), else its update (PI^2)
        Eigen::Vector2d step = Eigen::Vector2d::Zero();
        if (info.gradient.size() > 0) {
          if (info.gradient.size() == 2 && info.gradient.allFinite()) step = -info.gradient;
        } else if (info.updated) {
          step = info.update;
        }
        // used 0: every rollout of the batch diverged, so the arrow is no estimate
        rows.rows.push_back({backend, learner, ty, tt, step[0], step[1],
                             static_cast<long long>(info.used),
                             static_cast<long long>(info.excluded)});
        ++index;
      }
    }
    return {rows};
  };
  return u;
}

// The learning group whose learned policy Fig. 1 and the report's player show, if any
const LearningGroup* filmstrip_group(const SuiteSpec& spec) {
  for (const LearningGroup& g : spec.groups) {
    if (g.name == spec.filmstrip_group) return &g;
  }
  return nullptr;
}

// The learned theta of a finished learning run and whether it learned the task, for the
// runs that evaluate learned policies (transfer, robustness; `who` names them in errors)
std::pair<Eigen::VectorXd, bool> learned_run(const ResultStore& store, const std::string& group,
                                             const std::string& backend, const std::string& learner,
                                             std::uint64_t seed, const std::string& who) {
  const std::string key = fmt::format("learn/{}/{}/{}/{}", group, backend, learner, seed);
  const auto found =
      store.query("SELECT theta, learned FROM learning_runs WHERE key = '" + key + "'");
  if (found.empty()) throw RunError(who + " needs the finished run " + key);
  return {split_theta(found[0][0]), found[0][1] == "1"};
}

Unit transfer_unit(const Catalog& catalog, const SuiteSpec& spec, const LearningGroup& g,
                   const std::string& source, const std::string& learner, std::uint64_t seed,
                   const ResultStore& store) {
  Unit u;
  u.key = fmt::format("transfer/{}/{}/{}/{}", g.name, source, learner, seed);
  u.kind = "transfer";
  const auto [theta, learned] = learned_run(store, g.name, source, learner, seed, u.kind);
  LearningProblem problem = with_learner(g.base, *g.experiment, learner);
  // at the group's own step, and (with a refinement study) at the reference step
  std::vector<std::pair<int, std::string>> steps = {{0, "production"}};
  if (spec.refinement.enabled) steps.emplace_back(spec.refinement.reference_substeps, "reference");
  u.run = [&catalog, &spec, problem = std::move(problem), theta, learned, steps, group = g.name,
           source, learner, seed]() -> std::vector<StoreRows> {
    StoreRows rows{"transfer", {}};
    if (!learned) return {rows};  // only policies that learned the task on their engine
    for (const auto& [substeps, role] : steps) {
      const int used = substeps > 0 ? substeps : problem.task->episode().substeps;
      for (const std::string& target : spec.backends) {
        ProblemRollouts rollouts(problem, &catalog.backends.at(target), substeps);
        const RolloutSample s = rollouts.run(theta, StreamKey{seed}, true);
        rows.rows.push_back(
            {group, problem.policy_name, source, target, learner, static_cast<long long>(seed),
             static_cast<long long>(used), role, static_cast<long long>(rollouts.succeeded()),
             static_cast<long long>(s.diverged), s.diverged ? StoreValue{} : StoreValue{s.cost}});
      }
    }
    return {rows};
  };
  return u;
}

// The run Fig. 1 (and the report's player) shows on an engine: the first learned run,
// PI^2 first (the seed's Fig. 1 is a learned insertion), then the other learners, lowest
// seed first; an empty learner when none learned
struct FilmstripRun {
  std::string learner;
  std::uint64_t seed = 0;
  Eigen::VectorXd theta;
};
FilmstripRun filmstrip_run(const ResultStore& store, const std::string& group,
                           const std::string& backend) {
  const auto found = store.query(fmt::format(
      "SELECT learner, seed, theta FROM learning_runs WHERE grp = '{}' AND backend = '{}' AND "
      "learned = 1 ORDER BY learner != 'pi2', learner, seed LIMIT 1",
      group, backend));
  if (found.empty()) return {};
  return {found[0][0], std::stoull(found[0][1]), split_theta(found[0][2])};
}

Unit filmstrip_unit(const Catalog& catalog, const SuiteSpec& spec, const LearningGroup& g,
                    const std::string& backend, const ResultStore& store) {
  Unit u;
  u.key = "filmstrip/" + backend;
  u.kind = "filmstrip";
  const auto [learner, seed, theta] = filmstrip_run(store, g.name, backend);
  LearningProblem problem = with_learner(g.base, *g.experiment, learner.empty() ? "pi2" : learner);
  u.run = [&catalog, &spec, problem = std::move(problem), theta, learner, seed,
           backend]() -> std::vector<StoreRows> {
    StoreRows rows{"filmstrip", {}};
    if (learner.empty()) return {rows};  // nothing learned on this engine
    ProblemRollouts rollouts(problem, &catalog.backends.at(backend));
    rollouts.run(theta, StreamKey{seed}, true);
    const Trajectory& tr = rollouts.trajectory();
    // frames at equal fractions of the distance the peg travels (its centre path plus
    // half its length times the angle turned), so they show the motion, not the rest
    const double half_length = controlled_half_length(*problem.task);
    std::vector<double> travelled(static_cast<std::size_t>(tr.steps) + 1, 0.0);
    for (int t = 1; t <= tr.steps; ++t) {
      const State d = tr.body(t, 0) - tr.body(t - 1, 0);
      travelled[static_cast<std::size_t>(t)] = travelled[static_cast<std::size_t>(t - 1)] +
                                               std::hypot(d[0], d[1]) +
                                               half_length * std::abs(d[2]);
    }
    const double total = travelled.back();
    const int frames = spec.filmstrip_frames;
    int last_step = -1;
    for (int f = 0; f < frames; ++f) {
      int step = tr.steps;
      if (f < frames - 1 && total > 0.0) {
        const double target = total * f / (frames - 1);
        step = static_cast<int>(std::lower_bound(travelled.begin(), travelled.end(), target) -
                                travelled.begin());
      }
      if (step <= last_step) continue;
      last_step = step;
      const State& s = tr.body(step, 0);  // the actuated body, the one Fig. 1 moves
      rows.rows.push_back({backend, learner, static_cast<long long>(seed),
                           static_cast<long long>(step), s[0], s[1], s[2],
                           static_cast<long long>(tr.diverged)});
    }
    return {rows};
  };
  return u;
}

// Seed section 6: a learned policy on its own engine under the disturbances of a
// [robustness] or [stability] study, every magnitude, the same draws (common random
// numbers) for every policy and engine
Unit disturbance_unit(const Catalog& catalog, const DisturbanceStudy& study, const LearningGroup& g,
                      const std::string& backend, const std::string& learner, std::uint64_t seed,
                      const ResultStore& store) {
  Unit u;
  u.key = fmt::format("{}/{}/{}/{}/{}", study.table, g.name, backend, learner, seed);
  u.kind = study.table;
  const auto [theta, learned] = learned_run(store, g.name, backend, learner, seed, u.kind);
  LearningProblem problem = with_learner(g.base, *g.experiment, learner);
  u.run = [&catalog, &study, problem = std::move(problem), theta, learned, group = g.name, backend,
           learner, seed]() -> std::vector<StoreRows> {
    StoreRows rows{study.table, {}};
    if (!learned) return {rows};  // only policies that learned the task
    ProblemRollouts rollouts(problem, &catalog.backends.at(backend));
    for (const double magnitude : study.pushes.magnitudes) {
      long long successes = 0, diverged = 0;
      for (int j = 0; j < study.pushes.samples; ++j) {
        rollouts.set_disturbances(draw_disturbances(study.pushes, magnitude, j,
                                                    problem.task->episode().horizon,
                                                    problem.task->episode().control_period));
        (void)rollouts.run(theta, StreamKey{seed}, true);
        successes += rollouts.succeeded() ? 1 : 0;
        diverged += rollouts.trajectory().diverged ? 1 : 0;
      }
      rows.rows.push_back({group, problem.policy_name, backend, learner,
                           static_cast<long long>(seed), magnitude,
                           static_cast<long long>(study.pushes.samples), successes, diverged});
    }
    return {rows};
  };
  return u;
}

StoreValue real_or_null(double v) { return std::isnan(v) ? StoreValue{} : StoreValue{v}; }

// One point of the refinement study: its ladder on every engine (run_refinement).
Unit refine_unit(const Catalog& catalog, const SuiteSpec& spec, std::size_t index) {
  Unit u;
  u.key = fmt::format("refine/{}", index);
  u.kind = "refinement";
  u.run = [&catalog, &spec, index]() -> std::vector<StoreRows> {
    if (g_stop.load()) return {};
    const RefinementSpec& r = spec.refinement;
    const Eigen::VectorXd& theta = r.points[index];
    const EpisodeRunner run = [&](const std::string& backend, int substeps, double eps,
                                  int sample) {
      std::unique_ptr<World> world =
          catalog.backends.at(backend).create(r.base.settings_for(backend));
      if (eps > 0.0) {
        world = perturbed_world(std::move(world), eps,
                                StreamKey{index, static_cast<std::uint64_t>(substeps), 1,
                                          static_cast<std::uint64_t>(sample)});
      }
      ProblemRollouts rollouts(r.base, std::move(world), substeps);
      rollouts.run(theta, StreamKey{0}, true);
      StudyEpisode e;
      e.trajectory = rollouts.trajectory();
      e.success = rollouts.succeeded();
      return e;
    };
    const EpisodeSpec& ep = r.base.task->episode();
    const RefinementStudy study =
        run_refinement(spec.backends, r.settings, run, ep.control_period, ep.clearance);
    const auto point = static_cast<long long>(index);
    const std::string at = join_theta(theta);
    StoreRows rungs{"refinement", {}};
    for (const EngineLadder& e : study.engines) {
      for (const Rung& g : e.rungs) {
        rungs.rows.push_back({point,
                              at,
                              e.backend,
                              static_cast<long long>(g.substeps),
                              g.dt,
                              std::string(outcome_name(g.outcome)),
                              g.final_state[0],
                              g.final_state[1],
                              g.final_state[2],
                              real_or_null(g.deviation),
                              real_or_null(g.step_difference),
                              real_or_null(g.order),
                              g.impact_speed,
                              g.max_penetration,
                              static_cast<long long>(g.perturbed),
                              static_cast<long long>(g.perturbed_successes),
                              static_cast<long long>(g.perturbed_outcome_changes),
                              g.perturbed_spread,
                              static_cast<long long>(e.converged_substeps()),
                              e.verdict,
                              e.reason,
                              real_or_null(e.order)});
      }
    }
    StoreRows pairs{"refinement_pairs", {}};
    for (std::size_t k = 0; k < study.cross_engine.size(); ++k) {
      for (std::size_t p = 0; p < study.pairs.size(); ++p) {
        const auto [a, c] = study.pairs[p];
        const EngineLadder& ea = study.engines[static_cast<std::size_t>(a)];
        const EngineLadder& ec = study.engines[static_cast<std::size_t>(c)];
        pairs.rows.push_back({point, static_cast<long long>(r.settings.substeps[k]), ea.backend,
                              ec.backend, real_or_null(study.pair_distance[k][p]),
                              static_cast<long long>(ea.rungs[k].outcome == ec.rungs[k].outcome)});
      }
    }
    return {rungs, pairs};
  };
  return u;
}

// Landscape points whose outcome at the reference step may be indeterminate: those that
// differ there from a grid neighbour, from another engine or from their own production
// step. Each is rerun probe_samples times at the reference step from starts perturbed by
// [refinement] perturb; a point whose reruns do not all end as it did is indeterminate.
Unit probe_unit(const Catalog& catalog, const SuiteSpec& spec, const std::string& backend,
                const ResultStore& store) {
  Unit u;
  u.key = "probe/" + backend;
  u.kind = "probe";
  const LandscapeSpec& l = spec.landscape;
  const RefinementSpec& r = spec.refinement;
  using Point = std::pair<double, double>;
  std::map<std::string, std::map<Point, bool>> reference;
  std::map<Point, bool> production;
  for (const auto& row :
       store.query("SELECT backend, role, theta_y, theta_theta, success FROM landscape")) {
    const Point at{std::stod(row[2]), std::stod(row[3])};
    if (row[1] == "reference") reference[row[0]][at] = row[4] == "1";
    if (row[1] == "production" && row[0] == backend) production[at] = row[4] == "1";
  }
  const std::vector<double> ys = grid(l.y_min, l.y_max, l.granularity);
  const std::vector<double> ts = grid(l.theta_min, l.theta_max, l.granularity);
  struct Suspect {
    std::size_t i, j;
    bool success;
  };
  std::vector<Suspect> suspects;
  const std::map<Point, bool>& mine = reference[backend];
  for (std::size_t i = 0; i < ys.size(); ++i) {
    for (std::size_t j = 0; j < ts.size(); ++j) {
      const auto it = mine.find({ys[i], ts[j]});
      if (it == mine.end()) continue;
      const bool ok = it->second;
      bool suspect = production.count(it->first) && production.at(it->first) != ok;
      for (const auto& [other, points] : reference) {
        const auto o = points.find(it->first);
        suspect = suspect || (o != points.end() && o->second != ok);
      }
      const std::pair<long, long> steps[] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
      for (const auto& [di, dj] : steps) {
        const long ni = static_cast<long>(i) + di, nj = static_cast<long>(j) + dj;
        if (ni < 0 || nj < 0 || ni >= static_cast<long>(ys.size()) ||
            nj >= static_cast<long>(ts.size())) {
          continue;
        }
        const auto n =
            mine.find({ys[static_cast<std::size_t>(ni)], ts[static_cast<std::size_t>(nj)]});
        suspect = suspect || (n != mine.end() && n->second != ok);
      }
      if (suspect) suspects.push_back({i, j, ok});
    }
  }
  u.run = [&catalog, &l, &r, backend, ys, ts, suspects]() -> std::vector<StoreRows> {
    StoreRows rows{"probes", {}};
    for (const Suspect& p : suspects) {
      if (g_stop.load()) return {};
      int successes = 0;
      for (int k = 0; k < r.probe_samples; ++k) {
        std::unique_ptr<World> world = perturbed_world(
            catalog.backends.at(backend).create(l.base.settings_for(backend)),
            r.settings.perturbation, StreamKey{p.i, p.j, 2, static_cast<std::uint64_t>(k)});
        ProblemRollouts rollouts(l.base, std::move(world), r.reference_substeps);
        rollouts.run(Eigen::Vector2d(ys[p.i], ts[p.j]), StreamKey{0}, true);
        successes += rollouts.succeeded();
      }
      const int expected = p.success ? r.probe_samples : 0;
      rows.rows.push_back({backend, ys[p.i], ts[p.j], static_cast<long long>(r.reference_substeps),
                           static_cast<long long>(r.probe_samples),
                           static_cast<long long>(successes), static_cast<long long>(p.success),
                           static_cast<long long>(successes != expected)});
    }
    return {rows};
  };
  return u;
}

// ---- running units -------------------------------------------------------------------

std::string clock_text(double seconds) {
  const long s = std::lround(seconds);
  return fmt::format("{:02}:{:02}", s / 60, s % 60);
}

void print_progress(long done, long total, const std::string& key, const std::string& phase,
                    std::chrono::steady_clock::time_point start, const std::string& where) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double remaining = elapsed / static_cast<double>(done) * static_cast<double>(total - done);
  // under MPI, rank 0's stdout is a pseudo-terminal of the launcher even when the job's
  // output goes to a file: one line per run there
  if (where.empty() && isatty(STDOUT_FILENO) != 0) {
    fmt::print("\r[{}/{}] {} elapsed, ~{} remaining ({})   ", done, total, clock_text(elapsed),
               clock_text(remaining), phase);
  } else {
    fmt::print("[{}/{}] {} ({} elapsed{})\n", done, total, key, clock_text(elapsed), where);
  }
  std::fflush(stdout);  // a log file shows each finished run as it finishes
}

// Runs units in parallel, committing each as it finishes. Returns false if stopped.
bool run_units(std::vector<Unit>& units, ResultStore& store, int jobs, const std::string& phase,
               long& done, long total, std::chrono::steady_clock::time_point start) {
  // PEGLAB_TEST_KILL_AFTER=N (tests only): SIGKILL this process after N commits, to check
  // that --resume after a hard kill ends with every run present once and the same results
  static const long kill_after = [] {
    const char* v = std::getenv("PEGLAB_TEST_KILL_AFTER");
    return v ? std::atol(v) : 0L;
  }();
  static long committed_here = 0;
  std::mutex commit_mutex;
  std::exception_ptr failure;
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, units.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            if (g_stop.load()) return;
            std::vector<StoreRows> rows;
            const auto began = std::chrono::steady_clock::now();
            try {
              rows = units[i].run();
            } catch (...) {
              std::lock_guard<std::mutex> lock(commit_mutex);
              if (!failure) failure = std::current_exception();
              g_stop.store(true);
              return;
            }
            if (g_stop.load() && rows.empty()) return;  // interrupted inside the unit
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
            std::lock_guard<std::mutex> lock(commit_mutex);
            store.commit_run(units[i].key, units[i].kind, rows, units[i].id, seconds,
                             units[i].expected_cost);
            ++done;
            if (kill_after > 0 && ++committed_here >= kill_after) {
              std::raise(SIGKILL);  // test hook: die as `kill -9` would, mid-suite
            }
            print_progress(done, total, units[i].key, phase, start, "");
          }
          tsan_release(&units);
        });
  });
  tsan_acquire(&units);  // the join above, made visible to ThreadSanitizer
  if (isatty(STDOUT_FILENO) != 0) fmt::print("\n");
  if (failure) std::rethrow_exception(failure);
  return !g_stop.load();
}

void write_geometry(const Task& task, const std::string& path) {
  SceneRecorder recorder;
  const BodyId controlled = task.build(recorder);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw RunError("cannot write '" + path + "'");
  fmt::print(f, "name,cx,cy,half_width,half_height,angle\n");
  for (std::size_t i = 0; i < recorder.bodies.size(); ++i) {
    const BodyDef& b = recorder.bodies[i];
    if (i == controlled.index) {
      fmt::print(f, "peg,0,0,{},{},0\n", b.shape.half_width, b.shape.half_height);
    } else {
      fmt::print(f, "{},{},{},{},{},{}\n", b.name, b.pose.x, b.pose.y, b.shape.half_width,
                 b.shape.half_height, b.pose.theta);
    }
  }
  if (std::fclose(f) != 0) throw RunError("cannot write '" + path + "'");
}

void export_csvs(const ResultStore& store, const SuiteSpec& spec, const fs::path& csv) {
  fs::create_directories(csv);
  if (spec.sensitivity) {
    store.export_csv(
        "SELECT grp AS \"group\", policy, backend, learner, point, theta0, seed, learned, "
        "rollouts_to_success, iterations, final_noise_free_cost FROM sensitivity ORDER BY grp, "
        "backend, learner, point, seed",
        (csv / "sensitivity.csv").string());
  }
  if (!spec.dimension_cells.empty()) {
    store.export_csv(
        "SELECT grp AS \"group\", backend, learner, bases, dofs, parameters, seed, learned, "
        "rollouts_to_success, iterations, final_noise_free_cost FROM dimensions ORDER BY grp, "
        "backend, learner, bases, length(dofs), dofs, seed",
        (csv / "dimensions.csv").string());
  }
  for (const DisturbanceStudy& study : spec.disturbance_studies) {
    store.export_csv(
        "SELECT grp AS \"group\", policy, backend, learner, seed, magnitude, samples, "
        "successes, diverged, same_policy_as FROM (" +
            disturbance_rows_query(study.table) +
            ") ORDER BY grp, backend, learner, seed, magnitude",
        (csv / (study.table + ".csv")).string());
  }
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
  store.export_csv(
      "SELECT backend, substeps, role, theta_y, theta_theta, cost, success, diverged, "
      "impact_speed, max_penetration FROM landscape ORDER BY backend, substeps, theta_y, "
      "theta_theta",
      (csv / "landscape.csv").string());
  store.export_csv(
      "SELECT point, theta, backend, substeps, dt, outcome, x, y, theta_final, deviation, "
      "step_difference, observed_order, impact_speed, max_penetration, perturbed, "
      "perturbed_successes, perturbed_outcome_changes, perturbed_spread, converged_substeps, "
      "verdict, engine_order FROM refinement ORDER BY point, backend, substeps",
      (csv / "refinement.csv").string());
  store.export_csv(
      "SELECT point, substeps, backend_a, backend_b, distance, same_outcome FROM "
      "refinement_pairs ORDER BY point, substeps, backend_a, backend_b",
      (csv / "refinement_pairs.csv").string());
  store.export_csv(
      "SELECT backend, theta_y, theta_theta, substeps, samples, successes, success, "
      "indeterminate FROM probes ORDER BY backend, theta_y, theta_theta",
      (csv / "probes.csv").string());
  store.export_csv(fmt::format("SELECT backend, learner, theta_y, theta_theta, step_y, step_theta, "
                               "used, excluded, {} AS rollouts, {} AS exploration_variance FROM "
                               "arrows ORDER BY backend, learner, theta_y, theta_theta",
                               spec.landscape.arrow_rollouts, spec.landscape.arrow_variance),
                   (csv / "arrows.csv").string());
  store.export_csv(
      "SELECT grp AS \"group\", source_backend, target_backend, policy, learner, seed, substeps, "
      "role, success, diverged, cost FROM transfer "
      "ORDER BY grp, source_backend, target_backend, learner, seed, substeps",
      (csv / "transfer.csv").string());
  store.export_csv(
      "SELECT backend, step, x, y, theta, diverged FROM filmstrip ORDER BY backend, step",
      (csv / "filmstrip.csv").string());
  if (const LearningGroup* film = filmstrip_group(spec)) {
    write_geometry(*film->base.task, (csv / "geometry.csv").string());
  }
}

// players/learned.html: on each engine the policy Fig. 1 draws (its own learned one),
// side by side in one rollout player (README "Watching an episode"); "" when no engine
// learned the filmstrip group's task
std::string write_learned_player(const Catalog& catalog, const SuiteSpec& spec,
                                 const ResultStore& store, const fs::path& out) {
  const LearningGroup* film = filmstrip_group(spec);
  if (film == nullptr) return "";
  struct Panel {
    std::string backend;
    FilmstripRun run;
    LearningProblem problem;
  };
  std::vector<Panel> panels;  // kept alive while the page is made
  for (const std::string& backend : spec.backends) {
    FilmstripRun r = filmstrip_run(store, film->name, backend);
    if (r.learner.empty()) continue;
    LearningProblem problem = with_learner(film->base, *film->experiment, r.learner);
    panels.push_back({backend, std::move(r), std::move(problem)});
  }
  if (panels.empty()) return "";
  std::vector<PlayerRun> runs;
  for (const Panel& p : panels) {
    const BackendEntry& backend = catalog.backends.at(p.backend);
    runs.push_back({fmt::format("{} ({}, seed {})", p.backend, p.run.learner, p.run.seed),
                    [&p, &backend] { return backend.create(p.problem.settings_for(backend.name)); },
                    [&p] { return make_problem_policy(p.problem, p.run.theta, true); }});
  }
  const std::string page =
      player_page(*film->base.task, runs,
                  PlayerTitle{film->base.task_name, film->base.policy_name + " as learned", 0});
  fs::create_directories(out / "players");
  const fs::path path = out / "players" / "learned.html";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr || std::fwrite(page.data(), 1, page.size(), f) != page.size() ||
      std::fclose(f) != 0) {
    throw RunError("cannot write '" + path.string() + "'");
  }
  return "players/learned.html";
}

// Runs the figure script (an argument vector, no shell: any path works); returns what to
// say in the report about the figures.
std::string make_figures(const SuiteArgs& args, const SuiteSpec& spec, const fs::path& out) {
  // default: plots/plot_suite.py beside the suite file, else an installed peglab's
  // (<prefix>/share/peglab, the executable being <prefix>/bin/peglab), else the one of
  // the source tree this peglab was built from
  fs::path script = args.plot_script;
  if (script.empty()) {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    const fs::path installed = exe.parent_path().parent_path() / PEGLAB_INSTALLED_PLOT_SCRIPT;
    script = fs::path(spec.path).parent_path() / "plots" / "plot_suite.py";
    if (!fs::exists(script)) script = !ec && fs::exists(installed) ? installed : PEGLAB_PLOT_SCRIPT;
  }
  const std::vector<std::string> argv = {args.python, script.string(),
                                         "--csv",     (out / "csv").string(),
                                         "--figures", (out / "figures").string()};
  const std::string command = shell_quoted(argv);
  if (!fs::exists(script)) {
    return "the figure script " + script.string() +
           " was not found; to make the figures run: " + command;
  }
  if (run_program({args.python, "-c", "import matplotlib"}, true, &g_stop) != 0) {
    return fmt::format(
        "matplotlib is not available to {} (Debian: apt-get install python3-matplotlib); the "
        "data are in csv/; to make the figures run: {}",
        args.python, command);
  }
  fmt::print("figures: {}\n", command);
  std::fflush(stdout);  // before the script writes to the same stream
  if (run_program(argv, false, &g_stop) != 0) {
    return "the figure script failed; the data are in csv/; rerun: " + command;
  }
  return "";
}

// --resume may only finish what the same inputs started: the suite file and every
// experiment file it names, compared as parsed (comments and layout do not count), and the
// peglab version. Stores made before inputs were recorded are checked on the suite file.
void check_same_inputs(const ResultStore& store, const SuiteSpec& spec, const std::string& out) {
  const std::string version = store.meta("peglab_version");
  if (!version.empty() && version != PEGLAB_VERSION) {
    throw InputError(
        fmt::format("the results in '{}' were made by peglab {}, this is {}: finish them with that "
                    "version, or use another --out",
                    out, version, PEGLAB_VERSION));
  }
  bool recorded = false;
  for (const auto& [name, canonical] : spec.inputs) {
    const std::string stored = store.meta("input " + name);
    if (stored.empty()) continue;
    recorded = true;
    if (stored != canonical) {
      throw InputError(fmt::format(
          "{} changed since the results in '{}' were made from it: resume with the same "
          "inputs, or use another --out",
          name, out));
    }
  }
  // the same plugins, byte for byte: a rebuilt plugin may simulate something else
  std::set<std::pair<std::string, std::string>> stored_plugins;
  for (const auto& row : store.query("SELECT key, value FROM meta WHERE key LIKE 'plugin %'")) {
    stored_plugins.emplace(row[0].substr(7), row[1]);
  }
  std::set<std::pair<std::string, std::string>> plugins;
  for (const PluginRecord& p : spec.plugins) plugins.emplace(p.path, p.sha256);
  if (plugins != stored_plugins) {
    const auto describe = [](const auto& set) {
      std::string text;
      for (const auto& [path, sha] : set)
        text += fmt::format("{}{} (sha256 {})", text.empty() ? "" : ", ", path, sha.substr(0, 12));
      return text.empty() ? std::string("none") : text;
    };
    throw InputError(fmt::format(
        "the results in '{}' were made with the plugins {}; this run has {}: resume with the "
        "same plugins, or use another --out",
        out, describe(stored_plugins), describe(plugins)));
  }
  const std::string stored_text = store.meta("suite_file");
  if (!recorded && !stored_text.empty() && stored_text != spec.text) {
    throw InputError("'" + spec.path + "' differs from the suite file the results in '" + out +
                     "' were made from: resume with the same file");
  }
}

// ---- the plan: every unit of a suite, with its id and expected cost -----------------------

std::string suite_digest(const SuiteSpec& spec) {
  std::string text = "peglab " PEGLAB_VERSION "\n";
  for (const auto& [name, canonical] : spec.inputs) {
    text += fmt::format("input {}\n{}\n{}\n", name, canonical.size(), canonical);
  }
  for (const PluginRecord& p : spec.plugins) text += "plugin " + p.path + " " + p.sha256 + "\n";
  return sha256_of_text(text);
}

namespace {

// Physics steps of one episode of a problem's task
double episode_cost(const LearningProblem& problem, int substeps = 0) {
  const EpisodeSpec& e = problem.task->episode();
  return static_cast<double>(e.horizon) * (substeps > 0 ? substeps : e.substeps);
}

// Rollouts per iteration of a learner, from its parameters (a rough count for the queue's
// order, not a result)
double rollouts_per_iteration(const LearningProblem& problem) {
  const ParamSet& q = problem.learner_params;
  if (q.has("batch_size")) return q.integer("batch_size");
  if (q.has("perturbation_count")) {
    const double directions =
        std::max(q.integer("perturbation_count"), static_cast<int>(problem.initial.size()));
    return directions * (q.has("rollouts_per_estimate") ? q.integer("rollouts_per_estimate") : 1);
  }
  return 10.0;
}

// A learning run's upper bound: every iteration of its budget
double learning_cost(const LearningGroup& g, const std::string& learner) {
  const LearningProblem problem = with_learner(g.base, *g.experiment, learner);
  return problem.max_iterations * rollouts_per_iteration(problem) * episode_cost(problem);
}

void identify(std::vector<Unit>& units, const std::string& digest) {
  for (Unit& u : units) u.id = sha256_of_text(digest + "\n" + u.key);
}

}  // namespace

std::vector<Unit> plan_independent(const Catalog& catalog, const SuiteSpec& spec) {
  std::vector<Unit> units;
  for (const LearningGroup& g : spec.groups) {
    for (const std::string& backend : spec.backends) {
      for (const std::string& learner : g.learners) {
        const double cost = learning_cost(g, learner);
        for (std::uint64_t seed : spec.seeds) {
          units.push_back(learning_unit(catalog, g, backend, learner, seed));
          units.back().expected_cost = cost;
        }
      }
    }
  }
  for (const std::string& name : spec.sensitivity_groups) {
    const LearningGroup& g = *std::find_if(spec.groups.begin(), spec.groups.end(),
                                           [&](const LearningGroup& l) { return l.name == name; });
    const RerunSettings& runs = spec.sensitivity_runs;
    const double budget = runs.max_iterations > 0
                              ? static_cast<double>(runs.max_iterations) / g.base.max_iterations
                              : 1.0;
    for (std::size_t i = 0; i < spec.initial_points.size(); ++i) {
      for (const std::string& backend : spec.backends) {
        for (const std::string& learner : runs.learners_of(g)) {
          const double cost = budget * learning_cost(g, learner);
          for (std::uint64_t seed : runs.seeds.empty() ? spec.seeds : runs.seeds) {
            units.push_back(sensitivity_unit(catalog, spec, g, backend, learner, seed, i));
            units.back().expected_cost = cost;
          }
        }
      }
    }
  }
  for (const DimensionCell& cell : spec.dimension_cells) {
    for (const std::string& backend : spec.backends) {
      for (const std::string& learner : cell.group.learners) {
        const double cost = learning_cost(cell.group, learner);
        const RerunSettings& runs = spec.dimension_runs;
        for (std::uint64_t seed : runs.seeds.empty() ? spec.seeds : runs.seeds) {
          units.push_back(dimension_unit(catalog, cell, backend, learner, seed));
          units.back().expected_cost = cost;
        }
      }
    }
  }
  if (spec.refinement.enabled) {
    double ladder = 0.0;
    for (const int n : spec.refinement.settings.substeps) ladder += n;
    const double per_point = static_cast<double>(spec.backends.size()) * ladder *
                             episode_cost(spec.refinement.base, 1) *
                             (1 + spec.refinement.settings.samples);
    for (std::size_t i = 0; i < spec.refinement.points.size(); ++i) {
      units.push_back(refine_unit(catalog, spec, i));
      units.back().expected_cost = per_point;
    }
  }
  if (spec.landscape.enabled) {
    const LandscapeSpec& l = spec.landscape;
    const double points = static_cast<double>(grid(l.y_min, l.y_max, l.granularity).size() *
                                              grid(l.theta_min, l.theta_max, l.granularity).size());
    const double arrows =
        static_cast<double>(grid(l.y_min, l.y_max, l.arrow_granularity).size() *
                            grid(l.theta_min, l.theta_max, l.arrow_granularity).size());
    for (const std::string& backend : spec.backends) {
      units.push_back(landscape_unit(catalog, l, backend, 0, "production"));
      units.back().expected_cost = points * episode_cost(l.base);
      if (spec.refinement.enabled) {
        for (const int n : spec.refinement.landscape_substeps) {
          units.push_back(
              landscape_unit(catalog, l, backend, n,
                             n == spec.refinement.reference_substeps ? "reference" : "ladder"));
          units.back().expected_cost = points * episode_cost(l.base, n);
        }
      }
      for (const std::string& learner : l.arrow_learners) {
        units.push_back(arrow_unit(catalog, l, backend, learner, spec.seeds.front()));
        units.back().expected_cost = arrows * l.arrow_rollouts * episode_cost(l.base);
      }
    }
  }
  identify(units, suite_digest(spec));
  return units;
}

namespace {
bool probing(const SuiteSpec& spec) {
  return spec.landscape.enabled && spec.refinement.enabled && spec.refinement.probe_samples > 0;
}
long disturbance_runs(const SuiteSpec& spec, const LearningGroup& g) {
  return static_cast<long>(
      std::count_if(spec.disturbance_studies.begin(), spec.disturbance_studies.end(),
                    [&](const DisturbanceStudy& d) { return d.covers(g.name); }));
}
}  // namespace

long dependent_count(const SuiteSpec& spec) {
  long n = 0;
  for (const LearningGroup& g : spec.groups) {
    const long runs =
        static_cast<long>(spec.backends.size() * g.learners.size() * spec.seeds.size());
    n += runs * (1 + disturbance_runs(spec, g));
  }
  n += probing(spec) ? static_cast<long>(spec.backends.size()) : 0;
  return n + (spec.filmstrip_group.empty() ? 0 : static_cast<long>(spec.backends.size()));
}

std::vector<Unit> plan_dependent(const Catalog& catalog, const SuiteSpec& spec,
                                 const ResultStore& store, const std::set<std::string>& finished) {
  std::vector<Unit> units;
  const double reference = spec.refinement.enabled ? spec.refinement.reference_substeps : 0.0;
  for (const LearningGroup& g : spec.groups) {
    const double transfer_cost =
        static_cast<double>(spec.backends.size()) *
        (episode_cost(g.base) +
         (reference > 0 ? episode_cost(g.base, static_cast<int>(reference)) : 0.0));
    for (const std::string& source : spec.backends) {
      for (const std::string& learner : g.learners) {
        for (std::uint64_t seed : spec.seeds) {
          const std::string key =
              fmt::format("transfer/{}/{}/{}/{}", g.name, source, learner, seed);
          if (!finished.count(key)) {
            units.push_back(transfer_unit(catalog, spec, g, source, learner, seed, store));
            units.back().expected_cost = transfer_cost;
          }
        }
      }
    }
    if (g.name == spec.filmstrip_group) {
      for (const std::string& backend : spec.backends) {
        if (!finished.count("filmstrip/" + backend)) {
          units.push_back(filmstrip_unit(catalog, spec, g, backend, store));
          units.back().expected_cost = episode_cost(g.base);
        }
      }
    }
  }
  for (const DisturbanceStudy& study : spec.disturbance_studies) {
    for (const LearningGroup& g : spec.groups) {
      if (!study.covers(g.name)) continue;
      const double cost = static_cast<double>(study.pushes.magnitudes.size()) *
                          study.pushes.samples * episode_cost(g.base);
      for (const std::string& backend : spec.backends) {
        for (const std::string& learner : g.learners) {
          for (std::uint64_t seed : spec.seeds) {
            if (!finished.count(
                    fmt::format("{}/{}/{}/{}/{}", study.table, g.name, backend, learner, seed))) {
              units.push_back(disturbance_unit(catalog, study, g, backend, learner, seed, store));
              units.back().expected_cost = cost;
            }
          }
        }
      }
    }
  }
  if (probing(spec)) {
    for (const std::string& backend : spec.backends) {
      if (!finished.count("probe/" + backend)) {
        units.push_back(probe_unit(catalog, spec, backend, store));
        units.back().expected_cost =
            episode_cost(spec.landscape.base, spec.refinement.reference_substeps) *
            spec.refinement.probe_samples * 10.0;
      }
    }
  }
  identify(units, suite_digest(spec));
  return units;
}

}  // namespace suite_detail

using namespace suite_detail;

int run_suite(const Catalog& catalog, const SuiteArgs& args) {
  Messenger* messenger = args.messenger;
  const bool distributed = messenger != nullptr && messenger->size() > 1;
  if (distributed && messenger->rank() != 0) return serve_suite(catalog, args, *messenger);
  // made first, so that any error below also tells the workers to end
  const std::unique_ptr<Coordinator> workers =
      distributed ? std::make_unique<Coordinator>(*messenger) : nullptr;
  const SuiteSpec spec = load_suite(catalog, args.file);  // every input error before any run
  if (workers && !args.check && !args.plan) workers->start(suite_digest(spec));  // their inputs too
  if (args.plan) {
    fmt::print("key,kind,unit_id,expected_cost\n");
    for (const Unit& u : plan_independent(catalog, spec)) {
      fmt::print("{},{},{},{}\n", u.key, u.kind, u.id, u.expected_cost);
    }
    fmt::print(stderr,
               "{}: and {} runs built from these runs' results (transfer, filmstrip, "
               "robustness, stability, probes)\n",
               spec.path, dependent_count(spec));
    return 0;
  }
  if (args.check) {
    fmt::print("{}: ok ({} learning groups, {} backends, {} seeds)\n", args.file,
               spec.groups.size(), spec.backends.size(), spec.seeds.size());
    return 0;
  }
  const fs::path out(args.out);
  const fs::path store_path = out / "results.sqlite";
  std::error_code error;
  if (fs::exists(out, error) && !fs::is_directory(out, error)) {
    throw InputError("--out '" + out.string() + "' exists and is not a folder");
  }
  fs::create_directories(out, error);
  if (error) {
    throw InputError("--out '" + out.string() + "': cannot create the folder: " + error.message());
  }
  const FolderLock lock(out.string());  // before anything is read or written there
  if (fs::exists(store_path) && !args.resume) {
    throw InputError("'" + store_path.string() +
                     "' already holds results: use --resume to finish them, or another --out");
  }
  if (args.resume) ResultStore::check_resumable(store_path.string());
  ResultStore store(store_path.string());
  if (args.resume) check_same_inputs(store, spec, out.string());
  const std::string shard =
      args.shard_count > 0 ? fmt::format("{}/{}", args.shard_index, args.shard_count) : "";
  if (args.resume && store.meta("shard") != shard) {
    throw InputError(fmt::format(
        "the results in '{}' are {}; this run is {}: resume with the same --shard, or merge",
        out.string(),
        store.meta("shard").empty() ? "a whole suite" : "shard " + store.meta("shard"),
        shard.empty() ? "a whole suite" : "shard " + shard));
  }
  store.set_meta("shard", shard);
  store.set_meta("suite_file", spec.text);
  store.set_meta("suite_path", spec.path);
  for (const auto& [name, canonical] : spec.inputs) store.set_meta("input " + name, canonical);
  store.set_meta("peglab_version", PEGLAB_VERSION);
  for (const PluginRecord& p : spec.plugins) store.set_meta("plugin " + p.path, p.sha256);

  const int jobs = args.jobs > 0
                       ? args.jobs
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  g_stop.store(false);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  const std::set<std::string> finished = store.finished();
  std::vector<Unit> phase1 = plan_independent(catalog, spec);
  const bool sharded = args.shard_count > 0;
  if (sharded) {
    // the i-th independent run in the suite's order belongs to shard i mod N + 1: the
    // same units whatever was finished before, so a resumed shard does only its own
    std::vector<Unit> share;
    for (std::size_t i = 0; i < phase1.size(); ++i) {
      if (static_cast<int>(i % static_cast<std::size_t>(args.shard_count)) + 1 ==
          args.shard_index) {
        share.push_back(std::move(phase1[i]));
      }
    }
    phase1 = std::move(share);
  }
  const long total = static_cast<long>(phase1.size()) + (sharded ? 0 : dependent_count(spec));
  long done = static_cast<long>(finished.size());
  std::erase_if(phase1, [&](const Unit& u) { return finished.count(u.key) > 0; });
  const std::string where = workers ? fmt::format("{} worker processes (MPI)", workers->size() - 1)
                                    : fmt::format("{} thread(s)", jobs);
  fmt::print("suite {}: {} runs, {} already finished, {}; results in {}\n", spec.path, total, done,
             where, out.string());
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  const auto execute = [&](std::vector<Unit>& units, const std::string& phase) {
    return workers ? workers->run(units, store, phase, done, total, start)
                   : run_units(units, store, jobs, phase, done, total, start);
  };

  bool complete = execute(phase1, "learning and landscapes");
  if (complete && sharded) {
    if (workers) workers->release();
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    fmt::print(
        "shard {}/{} finished: its runs are in {}; combine the shards with `peglab merge OUT "
        "DIR_1 ... DIR_{}`\n",
        args.shard_index, args.shard_count, store_path.string(), args.shard_count);
    return 0;
  }
  if (complete) {
    std::vector<Unit> phase2 = plan_dependent(catalog, spec, store, finished);
    if (workers) workers->next_phase(store);
    complete = execute(phase2, "transfer, probes and filmstrip");
  }
  if (workers) workers->release();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!complete) {
    fmt::print("interrupted: {} of {} runs finished and kept in {}; rerun with --resume\n", done,
               total, store_path.string());
    return 1;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  store.set_meta("last_wall_seconds", fmt::format("{:.1f}", seconds));

  export_csvs(store, spec, out / "csv");
  const std::string player = write_learned_player(catalog, spec, store, out);
  const std::string figures_note = make_figures(args, spec, out);
  ReportInputs inputs;
  inputs.suite_path = spec.path;
  inputs.suite_text = spec.text;
  inputs.figures_dir = (out / "figures").string();
  inputs.description = spec.description;
  inputs.backends = spec.backends;
  for (const LearningGroup& g : spec.groups) {
    inputs.groups.push_back({g.name, g.base.policy_name, g.experiment_path, g.learners, g.sets,
                             g.base.task->episode().substeps, g.base.task_name,
                             controlled_body_name(*g.base.task)});
  }
  inputs.landscape = spec.landscape.enabled;
  if (spec.landscape.enabled)
    inputs.landscape_body = controlled_body_name(*spec.landscape.base.task);
  inputs.landscape_text =
      spec.landscape.enabled
          ? fmt::format(
                "θ_y ∈ [{}, {}], θ_θ ∈ [{}, {}], value grid {}, arrows every "
                "{} from {} rollouts each with exploration variance {} "
                "(erratum 3: with zero noise REINFORCE and PI² estimate "
                "nothing; 0.001 is Fig. 5's value), experiment {}",
                spec.landscape.y_min, spec.landscape.y_max, spec.landscape.theta_min,
                spec.landscape.theta_max, spec.landscape.granularity,
                spec.landscape.arrow_granularity, spec.landscape.arrow_rollouts,
                spec.landscape.arrow_variance, spec.landscape.experiment_path)
          : "";
  if (spec.refinement.enabled) {
    const RefinementSpec& f = spec.refinement;
    ReportRefinement& rr = inputs.refinement;
    rr.enabled = true;
    rr.experiment_path = f.experiment_path;
    rr.ladder = f.settings.substeps;
    rr.points = f.points.size();
    rr.tolerance = f.settings.tolerance;
    rr.perturbation = f.settings.perturbation;
    rr.samples = f.settings.samples;
    const LearningProblem& grid = spec.landscape.enabled ? spec.landscape.base : f.base;
    rr.production_substeps = grid.task->episode().substeps;
    rr.reference_substeps = f.reference_substeps;
    rr.probe_samples = f.probe_samples;
    if (spec.landscape.enabled) {
      rr.landscape_substeps = f.landscape_substeps;
      rr.landscape_substeps.push_back(rr.production_substeps);
      std::sort(rr.landscape_substeps.begin(), rr.landscape_substeps.end());
    }
    rr.control_period = grid.task->episode().control_period;
    rr.clearance = grid.task->episode().clearance;
  } else if (!spec.groups.empty()) {
    inputs.refinement.control_period = spec.groups.front().base.task->episode().control_period;
  }
  inputs.seeds = spec.seeds;
  inputs.sensitivity = spec.sensitivity;
  inputs.dimensions = !spec.dimension_cells.empty();
  for (const DisturbanceStudy& study : spec.disturbance_studies) {
    const DisturbanceSpec& d = study.pushes;
    ReportDisturbance& r = inputs.disturbances.emplace_back();
    r.table = study.table;
    r.noise = d.kind == DisturbanceKind::noise;
    r.text = r.noise
                 ? fmt::format(
                       "execution noise: at every control step a force with independent N(0, σ²) "
                       "components along x and y, σ the magnitude [N]; {} episodes per magnitude "
                       "and learned policy (draw seed {}; the same noise paths for every σ, policy "
                       "and engine)",
                       d.samples, d.seed)
                 : fmt::format(
                       "{} per episode, {}, {} {}..{} s; {} episodes per magnitude and learned "
                       "policy (draw seed {}; the same draws for every policy and engine)",
                       d.kind == DisturbanceKind::impulse
                           ? "velocity impulses [m/s], " + std::to_string(d.count)
                           : fmt::format("force pulses of {} s [N], {}", d.duration, d.count),
                       d.lateral ? "lateral (±x)" : "directions uniform on the circle",
                       d.at_first_contact ? "delay after the first contact" : "at a time in",
                       d.window_start, d.window_end, d.samples, d.seed);
  }
  for (const PluginRecord& p : spec.plugins) inputs.plugins.emplace_back(p.path, p.sha256);
  inputs.figures_note = figures_note;
  inputs.player = player;
  inputs.wall_seconds = seconds;
  inputs.parallelism = where;
  write_report(store, inputs, (out / "report.md").string());
  fmt::print("report: {}\n", (out / "report.md").string());
  return 0;
}

int run_merge(Catalog& catalog, const MergeArgs& args) {
  if (args.shards.empty()) throw InputError("peglab merge: give at least one shard folder");
  // what makes two stores parts of one suite: everything but the shard's own marks
  const auto identity = [](const ResultStore& store) {
    std::vector<std::pair<std::string, std::string>> kept;
    for (auto& [key, value] : store.all_meta()) {
      if (key == "shard" || key == "last_wall_seconds") continue;
      kept.emplace_back(key, value);
    }
    return kept;
  };
  std::vector<std::string> stores;
  std::vector<std::pair<std::string, std::string>> first;
  std::set<std::string> seen;
  for (const std::string& dir : args.shards) {
    const fs::path path = fs::path(dir) / "results.sqlite";
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      throw InputError("shard '" + dir + "' holds no results.sqlite (made by `peglab suite " +
                       "--shard K/N --out " + dir + "`)");
    }
    ResultStore::check_resumable(path.string());
    if (!seen.insert(fs::weakly_canonical(path).string()).second) {
      throw InputError("shard '" + dir + "' is named twice");
    }
    const ResultStore shard(path.string());
    if (shard.meta("suite_file").empty()) {
      throw InputError("shard '" + dir + "' is not a peglab suite store (no suite_file in meta)");
    }
    auto id = identity(shard);
    if (stores.empty()) {
      first = std::move(id);
    } else if (id != first) {
      std::string what = "its meta";
      for (const auto& [key, value] : first) {
        if (shard.meta(key) != value) {
          what = key;
          break;
        }
      }
      throw InputError(fmt::format(
          "shard '{}' is not a part of the same suite as '{}': its {} differs (another suite "
          "file, input, plugin or peglab version)",
          dir, args.shards.front(), what));
    }
    stores.push_back(path.string());
  }
  std::string suite_path = args.suite_file;
  for (const auto& [key, value] : first) {
    if (key == "suite_path" && suite_path.empty()) suite_path = value;
  }
  // the plugins the shards ran with, by path (their digests are compared on resume)
  for (const auto& [key, value] : first) {
    if (key.rfind("plugin ", 0) == 0) load_plugin(catalog, key.substr(7), "the shards' stores");
  }

  const fs::path out(args.out);
  std::error_code error;
  if (fs::exists(out, error) && !fs::is_directory(out, error)) {
    throw InputError("'" + out.string() + "' exists and is not a folder");
  }
  fs::create_directories(out, error);
  if (error) {
    throw InputError("'" + out.string() + "': cannot create the folder: " + error.message());
  }
  const fs::path merged_path = out / "results.sqlite";
  {
    const FolderLock lock(out.string());
    const bool existed = fs::exists(merged_path);
    if (existed) ResultStore::check_resumable(merged_path.string());
    ResultStore merged(merged_path.string());
    if (existed && identity(merged) != first && !identity(merged).empty()) {
      throw InputError("'" + merged_path.string() +
                       "' holds the results of another suite: merge into another folder");
    }
    for (const auto& [key, value] : first) merged.set_meta(key, value);
    merged.set_meta("shard", "");
    for (const std::string& path : stores) {
      merged.merge_from(path);
      fmt::print("merged {}\n", path);
    }
  }
  SuiteArgs finish;
  finish.file = suite_path;
  finish.out = args.out;
  finish.jobs = args.jobs;
  finish.resume = true;
  finish.plot_script = args.plot_script;
  finish.python = args.python;
  return run_suite(catalog, finish);
}

}  // namespace peglab
