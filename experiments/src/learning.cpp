#include "peglab/experiments/learning.hpp"

#include <fmt/format.h>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "peglab/core/errors.hpp"
#include "peglab/core/thread_annotations.hpp"
#include "peglab/learners/builtin.hpp"
#include "peglab/policies/builtin.hpp"

namespace peglab {
namespace {

const std::vector<std::string> kExperimentKeys = {
    "task",         "backend",           "policy",      "learner", "seed", "jobs", "max_iterations",
    "learned_dofs", "stop_when_learned", "description", "plugins"};

Dof dof_from_name(const ExperimentFile& file, const std::string& name) {
  if (name == "x") return Dof::x;
  if (name == "y") return Dof::y;
  if (name == "theta") return Dof::theta;
  throw InputError(file.where("experiment", "learned_dofs") + "unknown DOF '" + name +
                   "' in 'learned_dofs'; known: x, y, theta");
}

// The DMP exploration that gives a learner the samples it needs (seed section 4.1): PI^2
// explores in parameter space (eq. 8), REINFORCE in action space (eq. 13; the seed found
// parameter-space noise too much for it); FD perturbs theta itself and runs the policy
// without noise.
Exploration exploration_for(SampleNeeds needs) {
  switch (needs) {
    case SampleNeeds::parameter_noise:
      return Exploration::parameter;
    case SampleNeeds::score:
      return Exploration::action;
    case SampleNeeds::cost:
      break;
  }
  return Exploration::none;
}

std::vector<std::string> names_of(const auto& registry) {
  std::vector<std::string> names;
  for (const auto& e : registry.entries()) names.push_back(e.name);
  return names;
}

// The DMP's bases given as arrays: `centres` and `widths` (one number per basis
// function, the same count) in [policy] or [policy.<learner>], the later table winning.
// They replace the ParamSet's centre/width or basis_count spread.
const std::vector<std::string> kBasisArrays = {"centres", "widths"};

void apply_basis_arrays(DmpConfig& c, const ExperimentFile& file,
                        const std::vector<std::string>& tables) {
  std::optional<std::vector<double>> centres, widths;
  std::string centres_table, widths_table;
  for (const std::string& table : tables) {
    if (auto v = file.reals(table, "centres")) centres = v, centres_table = table;
    if (auto v = file.reals(table, "widths")) widths = v, widths_table = table;
  }
  if (!centres && !widths) return;
  if (!centres || !widths) {
    throw InputError(
        (centres ? file.where(centres_table, "centres") : file.where(widths_table, "widths")) +
        "'centres' and 'widths' go together: give both, one number per basis");
  }
  if (widths->size() != centres->size()) {
    throw InputError(file.where(widths_table, "widths") +
                     fmt::format("'widths' has {} numbers and 'centres' {}; one of each per basis",
                                 widths->size(), centres->size()));
  }
  for (const std::string& table : tables) {
    const std::optional<std::int64_t> count = file.integer(table, "basis_count");
    if (count && *count != static_cast<std::int64_t>(centres->size())) {
      throw InputError(
          file.where(table, "basis_count") +
          fmt::format("'basis_count' = {} but 'centres' has {} numbers", *count, centres->size()));
    }
  }
  for (double x : *centres) {
    if (!(x >= 0.0 && x <= 1.0)) {
      throw InputError(file.where(centres_table, "centres") + "every centre is a phase, in [0, 1]");
    }
  }
  for (double h : *widths) {
    if (!(h > 0.0 && std::isfinite(h))) {
      throw InputError(file.where(widths_table, "widths") + "every width must be finite and > 0");
    }
  }
  set_bases(c, *centres, *widths);
}

// The policy for the problem's learner: [policy], then [policy.<learner>] over it (so
// one file can give PI^2 and REINFORCE each the exploration noise that suits it), with
// the exploration that learner needs, and the initial theta and groups from it.
void resolve_policy(LearningProblem& p, const ExperimentFile& file) {
  ParamSet params = p.policy_params;
  const std::string learner_table = "policy." + p.learner_name;
  const bool dmp = p.policy_name == "dmp";
  file.apply(learner_table, params, dmp ? kBasisArrays : std::vector<std::string>{});
  if (dmp) {
    p.dmp = dmp_config_from(params);
    apply_basis_arrays(p.dmp, file, {"policy", learner_table});
    p.dmp.exploration = exploration_for(p.learner.needs);
    // noise only where theta is learned: the other DOFs run their deterministic DMP
    p.dmp.explored = {false, false, false};
    for (const Dof d : p.dofs) p.dmp.explored[static_cast<std::size_t>(d)] = true;
    const DmpPolicy prototype(p.dmp);
    p.initial = dmp_parameters(prototype, p.dofs);
    p.groups = dmp_parameter_groups(prototype, p.dofs);
  } else {
    if (p.learner.needs == SampleNeeds::parameter_noise) {
      throw InputError(file.where("experiment", "policy") +
                       fmt::format("learner '{}' needs parameter-space exploration records, "
                                   "which only the dmp policy makes; use policy = \"dmp\"",
                                   p.learner_name));
    }
    p.linear.stiffness = params.real("stiffness");
    p.linear.damping = params.real("damping");
    // a learner that needs only costs runs the policy without noise
    p.linear.variance = Eigen::Vector3d::Constant(
        p.learner.needs == SampleNeeds::cost ? 0.0 : params.real("variance"));
    p.initial = LinearGaussianPolicy(p.linear).parameters();
    p.groups.clear();
  }
}

}  // namespace

const ParamSet& LearningProblem::settings_for(const std::string& name) const {
  for (const auto& [backend_name, settings] : all_backend_settings) {
    if (backend_name == name) return settings;
  }
  throw InputError("no settings for backend '" + name + "'");
}

LearningProblem load_learning_problem(const Catalog& catalog, const ExperimentFile& file,
                                      const LearningOverrides& overrides) {
  file.require_subtables_in(
      "", {"experiment", "task", "policy", "learner", "backend", "cost", "disturbance"});
  file.require_keys_in("", {});
  file.require_keys_in("experiment", kExperimentKeys);
  file.require_subtables_in("learner", names_of(catalog.learners));
  file.require_subtables_in("backend", names_of(catalog.backends));
  // keys directly in [learner] or [backend] belong in one of their sub-tables
  file.require_keys_in("learner", {});
  file.require_keys_in("backend", {});
  // tables that hold keys only: a nested table there would be silently ignored
  for (const char* table : {"experiment", "task", "cost"}) file.require_leaf(table);
  for (const std::string& name : file.subtables("learner")) file.require_leaf("learner." + name);
  for (const std::string& name : file.subtables("backend")) file.require_leaf("backend." + name);
  for (const std::string& name : file.subtables("policy")) {
    if (catalog.learners.find(name) != nullptr) file.require_leaf("policy." + name);
  }
  (void)file.string("experiment", "description");  // only read by people, but a string

  LearningProblem p;
  p.learners = &catalog.learners;
  p.task_name = file.string("experiment", "task").value_or("peg_insertion");
  p.backend_name =
      overrides.backend.value_or(file.string("experiment", "backend").value_or("box2d"));
  p.policy_name = file.string("experiment", "policy").value_or("dmp");
  p.learner_name = overrides.learner.value_or(file.string("experiment", "learner").value_or("pi2"));
  const std::int64_t file_seed = file.integer("experiment", "seed").value_or(1);
  if (file_seed < 0) {
    throw InputError(file.where("experiment", "seed") + "'seed' must be a non-negative integer");
  }
  p.seed = overrides.seed.value_or(static_cast<std::uint64_t>(file_seed));
  const std::int64_t jobs = file.integer("experiment", "jobs").value_or(1);
  const std::int64_t max_iterations = file.integer("experiment", "max_iterations").value_or(100);
  if (jobs < 1 || jobs > 256) {
    throw InputError(file.where("experiment", "jobs") + "'jobs' must be in [1, 256]");
  }
  if (max_iterations < 1 || max_iterations > 1000000) {
    throw InputError(file.where("experiment", "max_iterations") +
                     "'max_iterations' must be in [1, 1000000]");
  }
  p.jobs = static_cast<int>(jobs);
  p.stop_when_learned = file.boolean("experiment", "stop_when_learned").value_or(true);
  p.max_iterations = static_cast<int>(max_iterations);

  // an unknown name in the file is reported at its line (a command-line one without)
  const auto named = [&](const char* key, bool from_file, auto&& lookup) -> decltype(auto) {
    try {
      return lookup();
    } catch (const InputError& e) {
      if (!from_file) throw;
      throw InputError(file.where("experiment", key) + e.what());
    }
  };
  const TaskEntry& task_entry =
      named("task", true, [&]() -> const TaskEntry& { return catalog.tasks.at(p.task_name); });
  p.backend = &named("backend", !overrides.backend,
                     [&]() -> const BackendEntry& { return catalog.backends.at(p.backend_name); });
  p.learner = named("learner", !overrides.learner,
                    [&]() -> const LearnerEntry& { return catalog.learners.at(p.learner_name); });

  ParamSet task_params = task_entry.default_params();
  file.apply("task", task_params);
  try {
    p.task = task_entry.make(task_params);
  } catch (const InputError& e) {  // a combination of keys: name the table
    throw InputError(file.where("task", "") + e.what());
  }
  if (p.task->episode().physics_steps() > EpisodeSpec::kMaxPhysicsSteps) {
    throw InputError(fmt::format(
        "{}a rollout of {} control steps x {} substeps is {} physics steps, more than the {} "
        "allowed",
        file.where("task", file.has_key("task", "substeps") ? "substeps" : "horizon"),
        p.task->episode().horizon, p.task->episode().substeps, p.task->episode().physics_steps(),
        EpisodeSpec::kMaxPhysicsSteps));
  }
  for (const BackendEntry& b : catalog.backends.entries()) {
    ParamSet settings = b.default_settings();
    file.apply("backend." + b.name, settings);
    p.all_backend_settings.emplace_back(b.name, std::move(settings));
  }
  p.backend_settings = p.settings_for(p.backend_name);
  // fail early: not built, bad settings; then an impossible start state or episode size
  std::unique_ptr<World> probe = p.backend->create(p.backend_settings);
  try {
    (void)RolloutRunner(std::move(probe), *p.task);
  } catch (const InputError& e) {
    throw InputError(file.where("task", "") + e.what());
  }
  // every [learner.<name>] is checked, not only this run's, so a typo in another
  // learner's table is found now
  for (const std::string& name : file.subtables("learner")) {
    ParamSet check = catalog.learners.at(name).default_params();
    file.apply("learner." + name, check);
  }
  p.learner_params = p.learner.default_params();
  file.apply("learner." + p.learner_name, p.learner_params);

  if (p.policy_name != "dmp" && p.policy_name != "linear_gaussian") {
    throw InputError(file.where("experiment", "policy") + "unknown policy '" + p.policy_name +
                     "' for learning; known: dmp, linear_gaussian");
  }
  p.policy_params = catalog.policies.at(p.policy_name).default_params();
  const std::vector<std::string> arrays =
      p.policy_name == "dmp" ? kBasisArrays : std::vector<std::string>{};
  file.apply("policy", p.policy_params, arrays);
  // every [policy.<learner>] is checked now, not only the one this run uses, so a suite
  // fails before its first run
  file.require_subtables_in("policy", names_of(catalog.learners));
  std::vector<std::string> policy_tables = {"policy"};
  for (const std::string& learner : file.subtables("policy")) {
    policy_tables.push_back("policy." + learner);
    ParamSet check = p.policy_params;
    file.apply(policy_tables.back(), check, arrays);
    if (p.policy_name == "dmp") {
      DmpConfig scratch = dmp_config_from(check);
      apply_basis_arrays(scratch, file, {"policy", policy_tables.back()});
    }
  }
  for (const std::string& table : policy_tables) {
    if (file.has_key(table, "exploration")) {
      throw InputError(file.where(table, "exploration") +
                       "'exploration' is chosen by the learner when learning (pi2: parameter "
                       "space, reinforce: action space, fd: none); remove it");
    }
  }
  if (p.policy_name == "dmp") {
    for (const std::string& d : file.strings("experiment", "learned_dofs")
                                    .value_or(std::vector<std::string>{"y", "theta"})) {
      const Dof dof = dof_from_name(file, d);
      if (std::find(p.dofs.begin(), p.dofs.end(), dof) != p.dofs.end()) {
        throw InputError(file.where("experiment", "learned_dofs") + "DOF '" + d +
                         "' is listed twice in 'learned_dofs'");
      }
      p.dofs.push_back(dof);
    }
    ParamSet cost_params("[cost]", {real_param("state_cost", 100.0, 0.0, 1e9, "Q (Table 1)"),
                                    real_param("control_cost", 1.0, 0.0, 1e9, "R (Table 1)"),
                                    real_param("terminal_cost", 0.0, 0.0, 1e9,
                                               "weight of |s_T - g| added at the end (PI^2)")});
    file.apply("cost", cost_params);
    p.cost.learned = p.dofs;
    p.cost.state_cost = cost_params.real("state_cost");
    p.cost.control_cost = cost_params.real("control_cost");
    p.cost.terminal_cost = cost_params.real("terminal_cost");
  } else if (file.has_table("cost")) {
    throw InputError(file.where("cost", "") +
                     "[cost] applies to the dmp policy; linear_gaussian uses eq. 2-3");
  }
  resolve_policy(p, file);
  return p;
}

LearningProblem with_learner(const LearningProblem& problem, const ExperimentFile& file,
                             const std::string& learner) {
  LearningProblem p = problem;
  p.learner_name = learner;
  p.learner = problem.learners->at(learner);
  p.learner_params = p.learner.default_params();
  file.apply("learner." + learner, p.learner_params);
  resolve_policy(p, file);
  return p;
}

ProblemRollouts::ProblemRollouts(const LearningProblem& problem, const BackendEntry* backend,
                                 int substeps)
    : problem_(problem),
      runner_((backend ? backend : problem.backend)
                  ->create(problem.settings_for(backend ? backend->name : problem.backend_name)),
              *problem.task, substeps) {}

ProblemRollouts::ProblemRollouts(const LearningProblem& problem, std::unique_ptr<World> world,
                                 int substeps)
    : problem_(problem), runner_(std::move(world), *problem.task, substeps) {}

namespace {

// The problem's two policies with parameters theta (without exploration when noise_free):
// by value, so that ProblemRollouts keeps each on the stack and its sample function sees
// the concrete type
DmpPolicy problem_dmp(const LearningProblem& problem, const Eigen::VectorXd& theta,
                      bool noise_free) {
  DmpConfig c = problem.dmp;
  if (noise_free) c.exploration = Exploration::none;
  DmpPolicy policy(c);
  set_dmp_parameters(policy, problem.dofs, theta);
  return policy;
}

LinearGaussianPolicy problem_linear(const LearningProblem& problem, const Eigen::VectorXd& theta,
                                    bool noise_free) {
  LinearGaussianConfig c = problem.linear;
  if (noise_free) c.variance.setZero();
  LinearGaussianPolicy policy(c);
  policy.set_parameters(theta);
  return policy;
}

}  // namespace

std::unique_ptr<Policy> make_problem_policy(const LearningProblem& problem,
                                            const Eigen::VectorXd& theta, bool noise_free) {
  if (problem.policy_name == "dmp") {
    return std::make_unique<DmpPolicy>(problem_dmp(problem, theta, noise_free));
  }
  return std::make_unique<LinearGaussianPolicy>(problem_linear(problem, theta, noise_free));
}

RolloutSample ProblemRollouts::run(const Eigen::VectorXd& theta, const StreamKey& key,
                                   bool noise_free) {
  RandomStream rng(key);
  const State& goal = problem_.task->episode().goal;
  if (problem_.policy_name == "dmp") {
    DmpPolicy policy = problem_dmp(problem_, theta, noise_free);
    runner_.run(policy, rng, trajectory_);
    return dmp_sample(policy, trajectory_, goal, problem_.cost,
                      declared_state_costs(*problem_.task, trajectory_));
  }
  LinearGaussianPolicy policy = problem_linear(problem_, theta, noise_free);
  runner_.run(policy, rng, trajectory_);
  return linear_gaussian_sample(policy, trajectory_, goal,
                                declared_state_costs(*problem_.task, trajectory_));
}

bool ProblemRollouts::succeeded() const {
  return !trajectory_.diverged && problem_.task->success(trajectory_);
}

LearningResult run_learning(const LearningProblem& problem,
                            const std::function<void(const IterationRecord&)>& on_iteration,
                            const std::atomic<bool>* stop) {
  LearnerSetup setup;
  setup.initial = problem.initial;
  setup.groups = problem.groups;
  setup.control_cost = problem.cost.control_cost;
  setup.key = learner_stream_key(problem.seed, problem.run);
  const std::unique_ptr<Learner> learner = problem.learner.make(problem.learner_params, setup);

  tbb::task_arena arena(problem.jobs);
  tbb::enumerable_thread_specific<std::unique_ptr<ProblemRollouts>> workers;
  ProblemRollouts evaluator(problem);
  LearningResult result;
  for (int iteration = 0; iteration <= problem.max_iterations; ++iteration) {
    if (stop != nullptr && stop->load()) {
      result.stopped = true;
      break;
    }
    IterationRecord record;
    record.iteration = iteration;
    record.batch_mean_cost = std::nan("");
    if (iteration > 0) {
      const std::vector<Eigen::VectorXd> thetas = learner->ask();
      std::vector<RolloutSample> batch(thetas.size());
      arena.execute([&] {
        tbb::parallel_for(std::size_t{0}, thetas.size(), [&](std::size_t k) {
          std::unique_ptr<ProblemRollouts>& w = workers.local();
          if (!w) w = std::make_unique<ProblemRollouts>(problem);
          // the stream depends on (seed, run, iteration, k) only: any thread count
          batch[k] =
              w->run(thetas[k],
                     StreamKey{problem.seed, problem.run, static_cast<std::uint64_t>(iteration), k},
                     false);
          tsan_release(&batch);
        });
      });
      tsan_acquire(&batch);  // the join above, made visible to ThreadSanitizer
      result.rollouts += static_cast<long>(thetas.size());
      const UpdateInfo info = learner->tell(batch);
      record.batch_mean_cost = info.mean_cost;
      record.excluded = info.excluded;
    }
    record.rollouts = result.rollouts;
    record.theta = learner->parameters();
    // noise-free: the key is irrelevant, no noise is drawn
    const RolloutSample evaluation = evaluator.run(record.theta, StreamKey{problem.seed}, true);
    // a diverged rollout stops early and its cost is a partial sum: never let it look good
    record.noise_free_cost =
        evaluation.diverged ? std::numeric_limits<double>::infinity() : evaluation.cost;
    record.success = evaluator.succeeded();
    if (on_iteration) on_iteration(record);
    result.records.push_back(record);
    result.learned = result.learned || record.success;
    if (record.success && problem.stop_when_learned) break;  // the stop rule
  }
  return result;
}

}  // namespace peglab
