#pragma once
// One learning problem (task, backend, learnable policy, learner, costs) resolved from an
// experiment file, and the loop that learns it. `peglab learn` runs one; `peglab suite`
// runs many. The loop is written once, in run_learning():
//   iteration 0: evaluate theta_0 without noise;
//   each further iteration: thetas = ask(); rollout k of the batch with the stream
//   (seed, run, iteration, k); tell(batch); evaluate the new theta without noise;
//   stop when that noise-free rollout succeeds ("task learned") or at max_iterations;
//   with stop_when_learned = false, go on to max_iterations and note the first success.

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "peglab/core/policy.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/learners/learner.hpp"
#include "peglab/plugin/catalog.hpp"

namespace peglab {

/// What the command line may override in an experiment file.
struct LearningOverrides {
  std::optional<std::string> backend;
  std::optional<std::string> learner;
  std::optional<std::uint64_t> seed;
};

/// A learning problem: which policy a learner searches on which task and engine. The
/// policy is any learnable PolicyEntry (peglab/core/policy.hpp); nothing here knows one by
/// name.
struct LearningProblem {
  std::string task_name;
  std::string policy_name;
  std::string backend_name;
  std::string learner_name;
  std::shared_ptr<const Task> task;
  const TaskEntry* task_entry = nullptr;  ///< owned by the Catalog
  ParamSet task_params;                   ///< [task] over the task's defaults: what made task
  const BackendEntry* backend = nullptr;  ///< owned by the Catalog
  ParamSet backend_settings;
  /// settings for every backend named in [backend.*] (and defaults for the others), so a
  /// policy learned on one engine can be evaluated on another with the file's settings
  std::vector<std::pair<std::string, ParamSet>> all_backend_settings;
  LearnerEntry learner;
  const Registry<LearnerEntry>* learners = nullptr;  ///< the Catalog's, for with_learner()
  ParamSet learner_params;
  const PolicyEntry* policy_entry = nullptr;  ///< owned by the Catalog
  ParamSet policy_params;  ///< [policy] over the policy's defaults; [policy.<learner>] not applied
  /// what the learnable policy was made from: policy_params with [policy.<learner>]
  ParamSet learning_policy_params;
  ParamSet cost_params;  ///< [cost] over the policy's learning-cost parameters
  /// the policy as this learner searches it: its theta, exploration and costs
  std::shared_ptr<const LearnablePolicy> policy;
  Eigen::VectorXd initial;  ///< theta_0: the policy's own, or another start ([sensitivity])
  std::uint64_t seed = 1;
  std::uint64_t run = 0;  ///< the run index in the random-stream key
  int max_iterations = 100;
  bool stop_when_learned = true;  ///< the stop rule: end at the first noise-free success
  int jobs = 1;

  const ParamSet& settings_for(const std::string& backend_name) const;
};

/// Resolves and validates everything; InputError naming file, line and key otherwise.
LearningProblem load_learning_problem(const Catalog& catalog, const ExperimentFile& file,
                                      const LearningOverrides& overrides = {});

/// The same problem with another learner (its [learner.<name>] and [policy.<name>] tables
/// applied, the policy remade for its needs).
LearningProblem with_learner(const LearningProblem& problem, const ExperimentFile& file,
                             const std::string& learner);

/// The same problem with one policy parameter changed (e.g. the exploration variance of a
/// suite's landscape arrows), the policy remade. InputError if the policy has no such
/// parameter or the value is out of its range.
LearningProblem with_policy_param(const LearningProblem& problem, const std::string& key,
                                  double value);

/// The same problem on the task made with some of its parameters changed (e.g. a study
/// sweeping friction), the policy remade on it (theta_0 kept). InputError naming the
/// parameter if the task has no such parameter, a value is out of its range, or the task
/// refuses the combination.
LearningProblem with_task_params(const LearningProblem& problem,
                                 const std::vector<std::pair<std::string, double>>& values);

/// The problem on another backend, with that backend's settings from the file.
LearningProblem on_backend(const LearningProblem& problem, const BackendEntry& backend);

/// What the problem's learner is made from: theta_0, the policy's blocks and R, and the
/// learner's own stream key.
LearnerSetup learner_setup(const LearningProblem& problem, const StreamKey& key);

/// The problem's policy at theta, without its exploration when noise_free: the policy
/// ProblemRollouts::run runs.
std::unique_ptr<Policy> make_problem_policy(const LearningProblem& problem,
                                            const Eigen::VectorXd& theta, bool noise_free);

/// Rollouts of a problem's policy on one world (one per thread).
class ProblemRollouts {
 public:
  /// On backend (default: the problem's own) with that backend's settings, at substeps
  /// physics steps per control step (0: the task's own).
  explicit ProblemRollouts(const LearningProblem& problem, const BackendEntry* backend = nullptr,
                           int substeps = 0);
  /// On a world the caller made (e.g. a perturbed one), which must be empty.
  ProblemRollouts(const LearningProblem& problem, std::unique_ptr<World> world, int substeps);
  /// One rollout with parameters theta and stream key; noise_free drops all exploration.
  RolloutSample run(const Eigen::VectorXd& theta, const StreamKey& key, bool noise_free);
  /// The trajectory of the last run.
  const Trajectory& trajectory() const { return trajectory_; }
  /// Whether the last run succeeded (and did not diverge).
  bool succeeded() const;
  const LearningProblem& problem() const { return problem_; }
  /// Outside pushes in the following runs (RolloutRunner::set_disturbances).
  void set_disturbances(std::vector<Disturbance> disturbances) {
    runner_.set_disturbances(std::move(disturbances));
  }

 private:
  const LearningProblem& problem_;
  RolloutRunner runner_;
  Trajectory trajectory_;
};

struct IterationRecord {
  int iteration = 0;
  long rollouts = 0;             ///< batch rollouts so far (noise-free ones not counted)
  double batch_mean_cost = 0.0;  ///< NaN at iteration 0 or when all were excluded
  int excluded = 0;              ///< diverged or non-finite samples in the batch
  double noise_free_cost = 0.0;  ///< infinite when that rollout diverged
  bool success = false;
  Eigen::VectorXd theta;
};

struct LearningResult {
  std::vector<IterationRecord> records;
  bool learned = false;  ///< a noise-free rollout succeeded at some iteration
  bool stopped = false;  ///< interrupted through the stop flag
  long rollouts = 0;     ///< batch rollouts in the whole run
  /// The record of the first noise-free success (its iteration, rollouts so far and
  /// theta), null if none; with stop_when_learned it is the last record.
  const IterationRecord* first_success() const {
    for (const IterationRecord& r : records) {
      if (r.success) return &r;
    }
    return nullptr;
  }
};

/// The loop above. on_iteration (may be empty) sees every record as it is made; stop
/// (may be null) is polled between iterations.
LearningResult run_learning(const LearningProblem& problem,
                            const std::function<void(const IterationRecord&)>& on_iteration,
                            const std::atomic<bool>* stop = nullptr);

}  // namespace peglab
