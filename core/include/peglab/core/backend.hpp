#pragma once
// What a backend registers: a factory for its World and its engine-specific settings.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "peglab/core/params.hpp"
#include "peglab/core/world.hpp"

namespace peglab {

struct BackendEntry {
  std::string name;
  std::string description;          ///< one line
  std::vector<ParamSpec> settings;  ///< engine-specific, set as "<name>.<key>"
  std::function<std::unique_ptr<World>(const ParamSet&)> make;
  /// False for a backend peglab knows but this binary was configured without;
  /// then missing_hint says which package to install and how to reconfigure.
  bool built = true;
  std::string missing_hint;

  ParamSet default_settings() const { return ParamSet("backend '" + name + "'", settings); }
  /// A new world, or InputError naming the missing package if the backend was not built.
  std::unique_ptr<World> create(const ParamSet& values) const;
  std::unique_ptr<World> create() const { return create(default_settings()); }
};

}  // namespace peglab
