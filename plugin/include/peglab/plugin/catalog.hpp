#pragma once
// The registries of one program: what backends, tasks, policies, learners and suite
// studies it knows, and the plugins that added to them (peglab/plugin/plugin.hpp).

#include <string>
#include <vector>

#include "peglab/core/backend.hpp"
#include "peglab/core/policy.hpp"
#include "peglab/core/registry.hpp"
#include "peglab/core/task.hpp"
#include "peglab/learners/learner.hpp"
#include "peglab/plugin/study_entry.hpp"

namespace peglab {

/// A plugin that was loaded: what a suite store and report record of it.
struct PluginRecord {
  std::string path;       ///< canonical absolute path of the shared library
  std::string sha256;     ///< of the file's bytes, lower-case hex
  std::string named_by;   ///< where it was asked for: "--plugin", "PEGLAB_PLUGIN_PATH", a file line
  std::string built_for;  ///< the peglab version whose headers it was compiled with
};

struct Catalog {
  Registry<BackendEntry> backends{"backend"};
  Registry<TaskEntry> tasks{"task"};
  Registry<PolicyEntry> policies{"policy"};
  Registry<LearnerEntry> learners{"learner"};
  Registry<StudyEntry> studies{"study"};
  /// In load order. Entries a plugin added have origin "plugin <path>".
  std::vector<PluginRecord> plugins;
};

}  // namespace peglab
