#pragma once
// The one --set grammar of every command, "<table>.<key>=<value>":
//   task.<key>       a task parameter       (task.horizon=50)
//   policy.<key>     a policy parameter     (policy.theta_y=1.5)
//   <backend>.<key>  an engine setting      (box2d.velocity_iterations=20; backend.box2d.<key>
//                    is the same, as an experiment file's [backend.box2d] spells it)
// and, for what reads an experiment file (learn, robustness, Python's Problem, a suite's
// `sets`), any other table of the file as written there: experiment.max_iterations=5,
// learner.pi2.h=5, policy.pi2.variance=0.01, cost.state_cost=10, disturbance.samples=5.
// A bare key is refused, with its prefixed spelling suggested.

#include <string>
#include <utility>
#include <vector>

#include "peglab/core/backend.hpp"
#include "peglab/core/params.hpp"
#include "peglab/core/policy.hpp"
#include "peglab/core/registry.hpp"
#include "peglab/core/task.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/plugin/catalog.hpp"

namespace peglab {

struct RunParams {
  ParamSet task;
  ParamSet policy;
  /// (backend name, its engine settings), one per backend in use
  std::vector<std::pair<std::string, ParamSet>> backends;

  const ParamSet& backend(const std::string& name) const;
};

/// Applies each "table.key=value" in order (task, policy, a backend in use); throws
/// InputError naming the assignment on any problem.
void apply_settings(RunParams& params, const std::vector<std::string>& assignments);

/// An assignment for an experiment file (ExperimentFile::set): "<backend>.<key>=v" becomes
/// "backend.<backend>.<key>=v", every other table is the file's own; a bare key, or one
/// without '=', is an InputError suggesting the prefixed spelling. `origin` replaces
/// "--set '<assignment>'" in the message (e.g. a suite file's line).
std::string experiment_assignment(const Catalog& catalog, const std::string& assignment,
                                  const std::string& origin = "");

/// Each assignment onto file, as experiment_assignment spells it; errors name the
/// assignment as the user wrote it ("--set '<assignment>'"), or `origin` when given.
void apply_experiment_sets(ExperimentFile& file, const Catalog& catalog,
                           const std::vector<std::string>& assignments,
                           const std::string& origin = "");

/// The backends a command runs on (its --backends): every built one when names is empty,
/// else the named ones in order. InputError for an unknown name, one not built into this
/// peglab (saying how to get it), or none at all ("--backends: no backend to <what>").
std::vector<const BackendEntry*> chosen_backends(const Registry<BackendEntry>& registry,
                                                 const std::vector<std::string>& names,
                                                 const std::string& what);

/// What rollout, compare, refine, check-task and render (and Python's peglab.rollout)
/// resolve before any work: the named task
/// and policy, the chosen backends (chosen_backends) and all their parameters at their
/// defaults with the --set assignments applied (InputError as there and apply_settings).
struct EpisodeSetup {
  const TaskEntry* task = nullptr;
  const PolicyEntry* policy = nullptr;
  std::vector<const BackendEntry*> backends;
  RunParams params;
};
EpisodeSetup resolve_episode_setup(const Registry<TaskEntry>& tasks,
                                   const Registry<PolicyEntry>& policies,
                                   const Registry<BackendEntry>& backends, const std::string& task,
                                   const std::string& policy,
                                   const std::vector<std::string>& backend_names,
                                   const std::vector<std::string>& sets, const std::string& what);

}  // namespace peglab
