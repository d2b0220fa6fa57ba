#include "peglab/experiments/settings.hpp"

#include <fmt/format.h>

#include "peglab/core/errors.hpp"

namespace peglab {

const ParamSet& RunParams::backend(const std::string& name) const {
  for (const auto& [backend_name, settings] : backends) {
    if (backend_name == name) return settings;
  }
  throw RunError("no settings for backend '" + name + "'");
}

namespace {

struct Split {
  std::string key;    // "table.key" as written
  std::string value;  // after the '='
};

Split split_assignment(const std::string& assignment, const std::string& label) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(label + ": expected table.key=value, e.g. task.horizon=50");
  }
  return {assignment.substr(0, eq), assignment.substr(eq + 1)};
}

// "task.horizon (a task parameter)" for a bare key that names one, else the grammar
std::string spelling_hint(const std::string& key, const std::vector<const ParamSet*>& tasks,
                          const std::vector<const ParamSet*>& policies,
                          const std::vector<std::pair<std::string, const ParamSet*>>& backends) {
  for (const ParamSet* p : tasks) {
    if (p->has(key)) return "task." + key + " (a parameter of " + p->owner() + ")";
  }
  for (const ParamSet* p : policies) {
    if (p->has(key)) return "policy." + key + " (a parameter of " + p->owner() + ")";
  }
  for (const auto& [name, p] : backends) {
    if (p->has(key)) return name + "." + key + " (an engine setting of " + name + ")";
  }
  return "task." + key + ", policy." + key + " or <backend>." + key;
}

std::string label_of(const std::string& assignment, const std::string& origin) {
  return origin.empty() ? "--set '" + assignment + "'" : origin;
}

}  // namespace

void apply_settings(RunParams& params, const std::vector<std::string>& assignments) {
  for (const std::string& assignment : assignments) {
    const std::string label = label_of(assignment, "");
    const auto [key, value] = split_assignment(assignment, label);
    const auto dot = key.find('.');
    if (dot == std::string::npos) {
      std::vector<std::pair<std::string, const ParamSet*>> backends;
      for (const auto& [name, settings] : params.backends) backends.emplace_back(name, &settings);
      throw InputError(fmt::format("{}: a key needs its table: {}", label,
                                   spelling_hint(key, {&params.task}, {&params.policy}, backends)));
    }
    std::string scope = key.substr(0, dot);
    std::string name = key.substr(dot + 1);
    if (scope == "backend" && name.find('.') != std::string::npos) {  // backend.<b>.<key>
      scope = name.substr(0, name.find('.'));
      name = name.substr(name.find('.') + 1);
    }
    try {
      if (scope == "task") {
        params.task.set_from_string(name, value);
        continue;
      }
      if (scope == "policy") {
        params.policy.set_from_string(name, value);
        continue;
      }
      std::string in_use;
      for (auto& [backend_name, settings] : params.backends) {
        in_use += (in_use.empty() ? "" : ", ") + backend_name;
        if (backend_name == scope) {
          settings.set_from_string(name, value);
          in_use.clear();
          break;
        }
      }
      if (!in_use.empty()) {
        throw InputError(
            fmt::format("the table must be task, policy or a backend in use ({})", in_use));
      }
    } catch (const InputError& e) {
      throw InputError(label + ": " + e.what());
    }
  }
}

std::string experiment_assignment(const Catalog& catalog, const std::string& assignment,
                                  const std::string& origin) {
  const std::string label = label_of(assignment, origin);
  const auto [key, value] = split_assignment(assignment, label);
  const auto dot = key.find('.');
  if (dot == std::string::npos) {
    std::vector<ParamSet> defaults;  // kept alive for the pointers below
    defaults.reserve(catalog.tasks.entries().size() + catalog.policies.entries().size() +
                     catalog.backends.entries().size());
    std::vector<const ParamSet*> tasks, policies;
    std::vector<std::pair<std::string, const ParamSet*>> backends;
    for (const TaskEntry& t : catalog.tasks.entries()) {
      tasks.push_back(&defaults.emplace_back(t.default_params()));
    }
    for (const PolicyEntry& p : catalog.policies.entries()) {
      policies.push_back(&defaults.emplace_back(p.default_params()));
    }
    for (const BackendEntry& b : catalog.backends.entries()) {
      backends.emplace_back(b.name, &defaults.emplace_back(b.default_settings()));
    }
    throw InputError(fmt::format("{}: a key needs its table: {}", label,
                                 spelling_hint(key, tasks, policies, backends)));
  }
  const std::string scope = key.substr(0, dot);
  if (catalog.backends.find(scope) != nullptr) return "backend." + assignment;
  return assignment;
}

void apply_experiment_sets(ExperimentFile& file, const Catalog& catalog,
                           const std::vector<std::string>& assignments, const std::string& origin) {
  for (const std::string& a : assignments) {
    const std::string label = origin.empty() ? "--set " + a : origin;
    file.set(experiment_assignment(catalog, a, origin), label);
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
