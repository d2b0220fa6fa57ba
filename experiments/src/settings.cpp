#include "peglab/experiments/settings.hpp"

#include "peglab/core/errors.hpp"

namespace peglab {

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
    } else if (scope == params.backend_name) {
      params.backend.set_from_string(name, value);
    } else {
      throw InputError("--set '" + key + "': the prefix must be 'policy' or the backend in use ('" +
                       params.backend_name + "'); task parameters take no prefix");
    }
  }
}

}  // namespace peglab
