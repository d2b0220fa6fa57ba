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

namespace peglab {
namespace {

const std::vector<std::string> kExperimentKeys = {
    "task",           "backend",           "policy",      "learner", "seed", "jobs",
    "max_iterations", "stop_when_learned", "description", "plugins"};

std::vector<std::string> names_of(const auto& registry) {
  std::vector<std::string> names;
  for (const auto& e : registry.entries()) names.push_back(e.name);
  return names;
}

// The tables an experiment file may hold, and which of them hold keys only
void check_layout(const Catalog& catalog, const ExperimentFile& file) {
  file.require_subtables_in(
      "", {"experiment", "task", "policy", "learner", "backend", "cost", "disturbance"});
  file.require_keys_in("", {});
  if (file.has_key("experiment", "learned_dofs")) {
    throw InputError(file.where("experiment", "learned_dofs") +
                     "'learned_dofs' is a parameter of the policy (the DMP's theta layout): "
                     "move it to [policy]");
  }
  file.require_keys_in("experiment", kExperimentKeys);
  file.require_subtables_in("learner", names_of(catalog.learners));
  file.require_subtables_in("backend", names_of(catalog.backends));
  file.require_subtables_in("policy", names_of(catalog.learners));
  // keys directly in [learner] or [backend] belong in one of their sub-tables
  file.require_keys_in("learner", {});
  file.require_keys_in("backend", {});
  // tables that hold keys only: a nested table there would be silently ignored
  for (const char* table : {"experiment", "task", "cost"}) file.require_leaf(table);
  for (const char* parent : {"learner", "backend", "policy"}) {
    for (const std::string& name : file.subtables(parent)) {
      file.require_leaf(std::string(parent) + "." + name);
    }
  }
  (void)file.string("experiment", "description");  // only read by people, but a string
}

// [experiment]'s numbers: seed, jobs, budget and stop rule
void read_run_keys(LearningProblem& p, const ExperimentFile& file,
                   const LearningOverrides& overrides) {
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
}

// An unknown name in the file is reported at its line (a command-line one without)
template <class Entry>
const Entry& named(const Registry<Entry>& registry, const std::string& name,
                   const ExperimentFile& file, const char* key, bool from_file) {
  try {
    return registry.at(name);
  } catch (const InputError& e) {
    if (!from_file) throw;
    throw InputError(file.where("experiment", key) + e.what());
  }
}

void resolve_task(LearningProblem& p, const TaskEntry& entry, const ExperimentFile& file) {
  p.task_entry = &entry;
  p.task_params = entry.default_params();
  file.apply("task", p.task_params);
  try {
    p.task = entry.make(p.task_params);
  } catch (const InputError& e) {  // a combination of keys: name the table
    throw InputError(file.where("task", "") + e.what());
  }
  const EpisodeSpec& ep = p.task->episode();
  if (ep.physics_steps() > EpisodeSpec::kMaxPhysicsSteps) {
    throw InputError(fmt::format(
        "{}a rollout of {} control steps x {} substeps is {} physics steps, more than the {} "
        "allowed",
        file.where("task", file.has_key("task", "substeps") ? "substeps" : "horizon"), ep.horizon,
        ep.substeps, ep.physics_steps(), EpisodeSpec::kMaxPhysicsSteps));
  }
}

// Settings for every backend, and a first world of the problem's: not built, bad settings,
// an impossible start state or episode size fail now
void resolve_backends(LearningProblem& p, const Catalog& catalog, const ExperimentFile& file) {
  for (const BackendEntry& b : catalog.backends.entries()) {
    ParamSet settings = b.default_settings();
    file.apply("backend." + b.name, settings);
    p.all_backend_settings.emplace_back(b.name, std::move(settings));
  }
  p.backend_settings = p.settings_for(p.backend_name);
  std::unique_ptr<World> probe = p.backend->create(p.backend_settings);
  try {
    (void)RolloutRunner(std::move(probe), *p.task);
  } catch (const InputError& e) {
    throw InputError(file.where("task", "") + e.what());
  }
}

// [learner.<name>]: every such table is checked, not only this run's, so a typo in another
// learner's table is found now
void resolve_learner(LearningProblem& p, const Catalog& catalog, const ExperimentFile& file) {
  for (const std::string& name : file.subtables("learner")) {
    ParamSet check = catalog.learners.at(name).default_params();
    file.apply("learner." + name, check);
  }
  p.learner_params = p.learner.default_params();
  file.apply("learner." + p.learner_name, p.learner_params);
}

// [policy] over the defaults; every [policy.<learner>] checked now, so a suite fails before
// its first run; a key the learner chooses is refused in any of them
void resolve_policy_tables(LearningProblem& p, const ExperimentFile& file) {
  const PolicyEntry& entry = *p.policy_entry;
  if (!entry.is_learnable()) {
    throw InputError(file.where("experiment", "policy") +
                     fmt::format("policy '{}' is not learnable: its entry declares no parameter "
                                 "vector (PolicyEntry::learnable)",
                                 entry.name));
  }
  p.policy_params = entry.default_params();
  file.apply("policy", p.policy_params);
  std::vector<std::string> tables = {"policy"};
  for (const std::string& learner : file.subtables("policy")) {
    tables.push_back("policy." + learner);
    ParamSet check = p.policy_params;
    file.apply(tables.back(), check);
  }
  for (const std::string& table : tables) {
    for (const std::string& key : entry.learnable.chosen_by_learner) {
      if (file.has_key(table, key)) {
        throw InputError(file.where(table, key) +
                         fmt::format("'{}' is chosen by the learner when learning (from what it "
                                     "needs of each rollout); remove it",
                                     key));
      }
    }
  }
  p.cost_params = ParamSet("[cost]", entry.learnable.cost_params);
  if (entry.learnable.cost_params.empty() && file.has_table("cost")) {
    throw InputError(file.where("cost", "") +
                     fmt::format("[cost] sets the learning cost of a policy that declares one; "
                                 "policy '{}' has none (its cost is fixed, e.g. the seed's eq. "
                                 "2-3)",
                                 entry.name));
  }
  file.apply("cost", p.cost_params);
}

// The learnable policy for a learner: [policy.<learner>] over [policy], the exploration
// that learner needs (params receives what it was made from); a learner the policy cannot
// serve is refused, naming what it needs and what the policy gives
std::shared_ptr<const LearnablePolicy> learnable_for(const LearningProblem& p,
                                                     const ExperimentFile& file,
                                                     const std::string& learner, SampleNeeds needs,
                                                     ParamSet& params) {
  const PolicyEntry& entry = *p.policy_entry;
  if (!entry.learnable.serves_needs(needs)) {
    std::string gives;
    for (const SampleNeeds n : entry.learnable.serves) {
      gives += (gives.empty() ? "" : "; ") + std::string(describe_needs(n));
    }
    throw InputError(file.where("experiment", "policy") +
                     fmt::format("learner '{}' needs {}, which policy '{}' cannot give (it "
                                 "gives: {})",
                                 learner, describe_needs(needs), entry.name, gives));
  }
  const std::string learner_table = "policy." + learner;
  params = p.policy_params;
  file.apply(learner_table, params);
  try {
    return entry.learnable.make(LearnableSetup{params, p.cost_params, needs, *p.task});
  } catch (const ParamError& e) {
    const std::string& table = file.has_key(learner_table, e.key()) ? learner_table : "policy";
    throw InputError(file.where(table, e.key()) + e.what());
  } catch (const InputError& e) {
    throw InputError(file.where("policy", "") + e.what());
  }
}

void make_learnable(LearningProblem& p, const ExperimentFile& file) {
  p.policy = learnable_for(p, file, p.learner_name, p.learner.needs, p.learning_policy_params);
  p.initial = p.policy->initial();
}

// every [policy.<learner>] makes its policy once now, for a learner the policy serves, so
// that a mistake in another learner's table stops a suite before its first run
void check_learner_tables(const LearningProblem& p, const Catalog& catalog,
                          const ExperimentFile& file) {
  for (const std::string& learner : file.subtables("policy")) {
    const SampleNeeds needs = catalog.learners.at(learner).needs;
    if (!p.policy_entry->learnable.serves_needs(needs)) continue;
    ParamSet scratch;
    (void)learnable_for(p, file, learner, needs, scratch);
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
  check_layout(catalog, file);
  LearningProblem p;
  p.learners = &catalog.learners;
  p.task_name = file.string("experiment", "task").value_or("peg_insertion");
  p.backend_name =
      overrides.backend.value_or(file.string("experiment", "backend").value_or("box2d"));
  p.policy_name = file.string("experiment", "policy").value_or("dmp");
  p.learner_name = overrides.learner.value_or(file.string("experiment", "learner").value_or("pi2"));
  read_run_keys(p, file, overrides);
  const TaskEntry& task_entry = named(catalog.tasks, p.task_name, file, "task", true);
  p.backend = &named(catalog.backends, p.backend_name, file, "backend", !overrides.backend);
  p.learner = named(catalog.learners, p.learner_name, file, "learner", !overrides.learner);
  p.policy_entry = &named(catalog.policies, p.policy_name, file, "policy", true);
  resolve_task(p, task_entry, file);
  resolve_backends(p, catalog, file);
  resolve_learner(p, catalog, file);
  resolve_policy_tables(p, file);
  check_learner_tables(p, catalog, file);
  make_learnable(p, file);
  return p;
}

LearningProblem with_learner(const LearningProblem& problem, const ExperimentFile& file,
                             const std::string& learner) {
  LearningProblem p = problem;
  p.learner_name = learner;
  p.learner = problem.learners->at(learner);
  p.learner_params = p.learner.default_params();
  file.apply("learner." + learner, p.learner_params);
  make_learnable(p, file);
  return p;
}

LearningProblem with_policy_param(const LearningProblem& problem, const std::string& key,
                                  double value) {
  LearningProblem p = problem;
  if (!p.learning_policy_params.has(key)) {
    throw InputError(fmt::format("policy '{}' has no parameter '{}'", p.policy_name, key));
  }
  p.learning_policy_params.set(key, value);
  p.policy = p.policy_entry->learnable.make(
      LearnableSetup{p.learning_policy_params, p.cost_params, p.learner.needs, *p.task});
  p.initial = p.policy->initial();
  return p;
}

LearningProblem with_task_params(const LearningProblem& problem,
                                 const std::vector<std::pair<std::string, double>>& values) {
  LearningProblem p = problem;
  for (const auto& [key, value] : values) {
    if (!p.task_params.has(key)) {
      throw InputError(fmt::format("task '{}' has no parameter '{}'", p.task_name, key));
    }
    p.task_params.set(key, value);
  }
  p.task = p.task_entry->make(p.task_params);
  const Eigen::VectorXd initial = p.initial;
  p.policy = p.policy_entry->learnable.make(
      LearnableSetup{p.learning_policy_params, p.cost_params, p.learner.needs, *p.task});
  p.initial = initial;
  return p;
}

LearningProblem on_backend(const LearningProblem& problem, const BackendEntry& backend) {
  LearningProblem p = problem;
  p.backend_name = backend.name;
  p.backend = &backend;
  p.backend_settings = p.settings_for(backend.name);
  return p;
}

LearnerSetup learner_setup(const LearningProblem& problem, const StreamKey& key) {
  LearnerSetup setup;
  setup.initial = problem.initial;
  setup.groups = problem.policy->groups();
  setup.control_cost = problem.policy->control_cost();
  setup.key = key;
  return setup;
}

std::unique_ptr<Policy> make_problem_policy(const LearningProblem& problem,
                                            const Eigen::VectorXd& theta, bool noise_free) {
  return problem.policy->make(theta, noise_free);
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

RolloutSample ProblemRollouts::run(const Eigen::VectorXd& theta, const StreamKey& key,
                                   bool noise_free) {
  RandomStream rng(key);
  const std::unique_ptr<SampledPolicy> policy = problem_.policy->make(theta, noise_free);
  runner_.run(*policy, rng, trajectory_);
  return policy->sample(trajectory_, *problem_.task);
}

bool ProblemRollouts::succeeded() const {
  return !trajectory_.diverged && problem_.task->success(trajectory_);
}

namespace {

// One batch of the learner's proposals, rollout k with the stream (seed, run, iteration,
// k) only, so the batch is the same for any thread count. `stop` is checked before each
// rollout, so that a stop request is honoured within one rollout, not one batch (a batch
// of 10 000 rollouts takes minutes); a stopped batch is incomplete and must be dropped.
std::vector<RolloutSample> run_batch(
    const LearningProblem& problem, const std::vector<Eigen::VectorXd>& thetas, int iteration,
    tbb::task_arena& arena,
    tbb::enumerable_thread_specific<std::unique_ptr<ProblemRollouts>>& workers,
    const std::atomic<bool>* stop) {
  std::vector<RolloutSample> batch(thetas.size());
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, thetas.size(), [&](std::size_t k) {
      if (stop != nullptr && stop->load()) return;
      std::unique_ptr<ProblemRollouts>& w = workers.local();
      if (!w) w = std::make_unique<ProblemRollouts>(problem);
      batch[k] = w->run(
          thetas[k], StreamKey{problem.seed, problem.run, static_cast<std::uint64_t>(iteration), k},
          false);
      tsan_release(&batch);
    });
  });
  tsan_acquire(&batch);  // the join above, made visible to ThreadSanitizer
  return batch;
}

}  // namespace

LearningResult run_learning(const LearningProblem& problem,
                            const std::function<void(const IterationRecord&)>& on_iteration,
                            const std::atomic<bool>* stop) {
  const std::unique_ptr<Learner> learner =
      problem.learner.make(problem.learner_params,
                           learner_setup(problem, learner_stream_key(problem.seed, problem.run)));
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
      const std::vector<RolloutSample> batch =
          run_batch(problem, thetas, iteration, arena, workers, stop);
      if (stop != nullptr && stop->load()) {  // the batch is incomplete: never told
        result.stopped = true;
        break;
      }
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
