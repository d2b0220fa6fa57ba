#include "peglab/experiments/settings.hpp"

#include "peglab/core/errors.hpp"

namespace peglab {

const ParamSet& RunParams::backend(const std::string& name) const {
  for (const auto& [backend_name, settings] : backends) {
    if (backend_name == name) return settings;
  }
  throw RunError("no settings for backend '" + name + "'");
}

void apply_settings(RunParams& params, const std::vector<std::string>& assignments) {
  for (const std::string& assignment : assignments) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("--set '" + assignment + "': expected key=value");
    }
    const std::string key = assignment.substr(0, eq);
    const std::string value = assignment.substr(eq + 1);
    const auto dot = key.find('.');
    if (dot == std::string::npos) {
      params.task.set_from_string(key, value);
      continue;
    }
    const std::string scope = key.substr(0, dot);
    const std::string name = key.substr(dot + 1);
    if (scope == "policy") {
      params.policy.set_from_string(name, value);
      continue;
    }
    bool found = false;
    std::string in_use;
    for (auto& [backend_name, settings] : params.backends) {
      in_use += (in_use.empty() ? "" : ", ") + backend_name;
      if (backend_name == scope) {
        settings.set_from_string(name, value);
        found = true;
      }
    }
    if (!found) {
      throw InputError("--set '" + key + "': the prefix must be 'policy' or a backend in use (" +
                       in_use + "); task parameters take no prefix");
    }
  }
}

std::vector<const BackendEntry*> chosen_backends(const Registry<BackendEntry>& registry,
                                                 const std::vector<std::string>& names,
                                                 const std::string& what) {
  std::vector<const BackendEntry*> backends;
  if (names.empty()) {
    for (const BackendEntry& b : registry.entries()) {
      if (b.built) backends.push_back(&b);
    }
  } else {
    for (const std::string& name : names) {
      const BackendEntry& b = registry.at(name);
      if (!b.built) b.create();  // throws the "not built" message
      backends.push_back(&b);
    }
  }
  if (backends.empty()) throw InputError("--backends: no backend to " + what);
  return backends;
}

EpisodeSetup resolve_episode_setup(const Registry<TaskEntry>& tasks,
                                   const Registry<PolicyEntry>& policies,
                                   const Registry<BackendEntry>& backends, const std::string& task,
                                   const std::string& policy,
                                   const std::vector<std::string>& backend_names,
                                   const std::vector<std::string>& sets, const std::string& what) {
  EpisodeSetup setup;
  setup.task = &tasks.at(task);
  setup.policy = &policies.at(policy);
  setup.backends = chosen_backends(backends, backend_names, what);
  setup.params = RunParams{setup.task->default_params(), setup.policy->default_params(), {}};
  for (const BackendEntry* b : setup.backends) {
    setup.params.backends.emplace_back(b->name, b->default_settings());
  }
  apply_settings(setup.params, sets);
  return setup;
}

}  // namespace peglab
