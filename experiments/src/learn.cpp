#include "peglab/experiments/learn.hpp"

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "peglab/core/errors.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/learners/builtin.hpp"
#include "peglab/learners/samples.hpp"
#include "peglab/policies/builtin.hpp"
#include "peglab/policies/dmp.hpp"
#include "peglab/policies/linear_gaussian.hpp"

namespace peglab {
namespace {

const std::vector<std::string> kExperimentKeys = {"task",           "backend",      "policy",
                                                  "learner",        "seed",         "jobs",
                                                  "max_iterations", "learned_dofs", "description"};

Dof dof_from_name(const ExperimentFile& file, const std::string& name) {
  if (name == "x") return Dof::x;
  if (name == "y") return Dof::y;
  if (name == "theta") return Dof::theta;
  throw InputError(file.where("experiment", "learned_dofs") + "unknown DOF '" + name +
                   "' in 'learned_dofs'; known: x, y, theta");
}

// Which exploration each learner needs from the DMP (seed section 4.1): PI^2 explores
// in parameter space (eq. 8), REINFORCE in action space (eq. 13); FD perturbs theta
// itself and runs the policy without noise.
Exploration exploration_for(const std::string& learner) {
  if (learner == "pi2") return Exploration::parameter;
  if (learner == "reinforce") return Exploration::action;
  return Exploration::none;
}

// Everything a rollout needs, made once per thread.
struct Worker {
  std::unique_ptr<RolloutRunner> runner;
  Trajectory trajectory;
};

}  // namespace

int run_learn(const Catalog& catalog, const LearnArgs& args) {
  const ExperimentFile file = ExperimentFile::load(args.experiment);
  file.require_subtables_in("", {"experiment", "task", "policy", "learner", "backend", "cost"});
  file.require_keys_in("", {});
  file.require_keys_in("experiment", kExperimentKeys);

  const std::string task_name = file.string("experiment", "task").value_or("peg_insertion");
  const std::string backend_name =
      args.backend.value_or(file.string("experiment", "backend").value_or("box2d"));
  const std::string policy_name = file.string("experiment", "policy").value_or("dmp");
  const std::string learner_name =
      args.learner.value_or(file.string("experiment", "learner").value_or("pi2"));
  const std::uint64_t seed = args.seed.value_or(
      static_cast<std::uint64_t>(file.integer("experiment", "seed").value_or(1)));
  const int jobs =
      args.jobs.value_or(static_cast<int>(file.integer("experiment", "jobs").value_or(1)));
  const int max_iterations =
      static_cast<int>(file.integer("experiment", "max_iterations").value_or(100));
  if (jobs < 1) throw InputError(file.where("experiment", "jobs") + "'jobs' must be >= 1");
  if (max_iterations < 1) {
    throw InputError(file.where("experiment", "max_iterations") + "'max_iterations' must be >= 1");
  }

  const TaskEntry& task_entry = catalog.tasks.at(task_name);
  const BackendEntry& backend_entry = catalog.backends.at(backend_name);
  Registry<LearnerEntry> learners{"learner"};
  register_builtin_learners(learners);
  const LearnerEntry& learner_entry = learners.at(learner_name);

  ParamSet task_params = task_entry.default_params();
  file.apply("task", task_params);
  ParamSet backend_settings = backend_entry.default_settings();
  file.require_subtables_in("backend", {backend_name});
  file.apply("backend." + backend_name, backend_settings);
  ParamSet learner_params = learner_entry.default_params();
  for (const std::string& name : file.subtables("learner")) learners.at(name);  // names known?
  file.apply("learner." + learner_name, learner_params);

  const std::unique_ptr<Task> task = task_entry.make(task_params);
  const EpisodeSpec& episode = task->episode();
  (void)backend_entry.create(backend_settings);  // fail early (not built, bad settings)

  // the policy and how its rollouts become samples
  std::vector<Dof> dofs;
  DmpConfig dmp_config;
  LinearGaussianConfig linear_config;
  DmpCostSpec cost_spec;
  Eigen::VectorXd initial;
  std::vector<int> groups;
  if (policy_name == "dmp") {
    ParamSet policy_params = catalog.policies.at("dmp").default_params();
    file.apply("policy", policy_params);
    dmp_config = dmp_config_from(policy_params);
    dmp_config.exploration = exploration_for(learner_name);
    for (const std::string& d : file.strings("experiment", "learned_dofs")
                                    .value_or(std::vector<std::string>{"y", "theta"})) {
      dofs.push_back(dof_from_name(file, d));
    }
    ParamSet cost_params("[cost]", {real_param("state_cost", 100.0, 0.0, 1e9, "Q (Table 1)"),
                                    real_param("control_cost", 1.0, 0.0, 1e9, "R (Table 1)"),
                                    real_param("terminal_cost", 0.0, 0.0, 1e9,
                                               "weight of |s_T - g| added at the end (PI^2)")});
    file.apply("cost", cost_params);
    cost_spec.learned = dofs;
    cost_spec.state_cost = cost_params.real("state_cost");
    cost_spec.control_cost = cost_params.real("control_cost");
    cost_spec.terminal_cost = cost_params.real("terminal_cost");
    const DmpPolicy prototype(dmp_config);
    initial = dmp_parameters(prototype, dofs);
    groups = dmp_parameter_groups(prototype, dofs);
  } else if (policy_name == "linear_gaussian") {
    ParamSet policy_params = catalog.policies.at("linear_gaussian").default_params();
    file.apply("policy", policy_params);
    linear_config.stiffness = policy_params.real("stiffness");
    linear_config.damping = policy_params.real("damping");
    linear_config.variance =
        Eigen::Vector3d::Constant(learner_name == "fd" ? 0.0 : policy_params.real("variance"));
    initial = LinearGaussianPolicy(linear_config).parameters();
  } else {
    throw InputError(file.where("experiment", "policy") + "unknown policy '" + policy_name +
                     "' for learning; known: dmp, linear_gaussian");
  }

  LearnerSetup setup;
  setup.initial = initial;
  setup.groups = groups;
  setup.key = learner_stream_key(seed, 0);
  const std::unique_ptr<Learner> learner = learner_entry.make(learner_params, setup);

  // one sample from one rollout of parameters theta (deterministic when noise_free)
  auto rollout = [&](Worker& w, const Eigen::VectorXd& theta, StreamKey key,
                     bool noise_free) -> RolloutSample {
    if (!w.runner)
      w.runner = std::make_unique<RolloutRunner>(backend_entry.create(backend_settings), *task);
    RandomStream rng(key);
    if (policy_name == "dmp") {
      DmpConfig c = dmp_config;
      if (noise_free) c.exploration = Exploration::none;
      DmpPolicy policy(c);
      set_dmp_parameters(policy, dofs, theta);
      w.runner->run(policy, rng, w.trajectory);
      return dmp_sample(policy, w.trajectory, episode.goal, cost_spec);
    }
    LinearGaussianConfig c = linear_config;
    if (noise_free) c.variance.setZero();
    LinearGaussianPolicy policy(c);
    policy.set_parameters(theta);
    w.runner->run(policy, rng, w.trajectory);
    return linear_gaussian_sample(policy, w.trajectory, episode.goal);
  };

  std::filesystem::create_directories(args.out);
  const std::string csv_path = (std::filesystem::path(args.out) / "learn.csv").string();
  std::FILE* csv = std::fopen(csv_path.c_str(), "w");
  if (csv == nullptr) throw RunError("cannot write '" + csv_path + "'");
  std::string header = "iteration,rollouts,batch_mean_cost,excluded,noise_free_cost,success";
  for (Eigen::Index i = 0; i < initial.size(); ++i) header += fmt::format(",theta_{}", i);
  fmt::print(csv, "{}\n", header);

  tbb::task_arena arena(jobs);
  tbb::enumerable_thread_specific<Worker> workers;
  Worker main_worker;
  long rollouts = 0;
  bool learned = false;
  fmt::print("learning {} on {} with {} ({} parameters), seed {}, {} thread(s)\n", task_name,
             backend_name, learner_name, initial.size(), seed, jobs);
  fmt::print("{:>9} {:>9} {:>14} {:>16} {:>8}\n", "iteration", "rollouts", "batch mean cost",
             "noise-free cost", "success");
  for (int iteration = 0; iteration <= max_iterations; ++iteration) {
    double batch_mean = std::nan("");
    int excluded = 0;
    if (iteration > 0) {
      const std::vector<Eigen::VectorXd> thetas = learner->ask();
      std::vector<RolloutSample> batch(thetas.size());
      arena.execute([&] {
        tbb::parallel_for(std::size_t{0}, thetas.size(), [&](std::size_t k) {
          // the stream depends on (seed, run, iteration, k) only: any thread count
          batch[k] = rollout(workers.local(), thetas[k],
                             StreamKey{seed, 0, static_cast<std::uint64_t>(iteration), k}, false);
        });
      });
      rollouts += static_cast<long>(thetas.size());
      const UpdateInfo info = learner->tell(batch);
      batch_mean = info.mean_cost;
      excluded = info.excluded;
      if (!info.message.empty()) fmt::print("  note: {}\n", info.message);
    }
    const Eigen::VectorXd& theta = learner->parameters();
    const RolloutSample eval = rollout(main_worker, theta, StreamKey{seed, 0, 0, 0}, true);
    const bool success =
        !main_worker.trajectory.diverged && task->success(main_worker.trajectory.final_state());
    fmt::print("{:>9} {:>9} {:>14.6g} {:>16.6g} {:>8}\n", iteration, rollouts, batch_mean,
               eval.cost, success);
    std::string row = fmt::format("{},{},{},{},{},{}", iteration, rollouts, batch_mean, excluded,
                                  eval.cost, success ? 1 : 0);
    for (Eigen::Index i = 0; i < theta.size(); ++i) row += fmt::format(",{}", theta[i]);
    fmt::print(csv, "{}\n", row);
    std::fflush(csv);
    if (success) {  // the stop rule: a noise-free rollout succeeds
      learned = true;
      break;
    }
  }
  if (std::fclose(csv) != 0) throw RunError("cannot write '" + csv_path + "'");
  if (learned) {
    fmt::print("task learned after {} iterations and {} rollouts\n", learner->iteration(),
               rollouts);
  } else {
    fmt::print("not learned within {} iterations ({} rollouts); last noise-free cost above\n",
               max_iterations, rollouts);
  }
  fmt::print("records: {}\n", csv_path);
  return 0;
}

}  // namespace peglab
