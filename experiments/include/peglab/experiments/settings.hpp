#pragma once
// Resolving "key=value" settings onto the parameters of a task, a policy and backends:
// a bare key is a task parameter, "policy.<key>" a policy parameter and
// "<backend>.<key>" an engine setting of that backend.

#include <string>
#include <utility>
#include <vector>

#include "peglab/core/backend.hpp"
#include "peglab/core/params.hpp"
#include "peglab/core/registry.hpp"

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

}  // namespace peglab
