#pragma once
// Resolving "key=value" settings onto the parameters of a task, a policy and backends:
// a bare key is a task parameter, "policy.<key>" a policy parameter and
// "<backend>.<key>" an engine setting of that backend.

#include <string>
#include <utility>
#include <vector>

#include "peglab/core/backend.hpp"
#include "peglab/core/params.hpp"
#include "peglab/core/policy.hpp"
#include "peglab/core/registry.hpp"
#include "peglab/core/task.hpp"

namespace peglab {

struct RunParams {
  ParamSet task;
  ParamSet policy;
  /// (backend name, its engine settings), one per backend in use
  std::vector<std::pair<std::string, ParamSet>> backends;

  const ParamSet& backend(const std::string& name) const;
};

/// Applies each "key=value" in order; throws InputError naming the key on any problem.
void apply_settings(RunParams& params, const std::vector<std::string>& assignments);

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
