#pragma once
// Registers every backend peglab knows. Those this binary was configured without are
// registered as not built, so that asking for one names the package to install.

#include "peglab/core/backend.hpp"
#include "peglab/core/registry.hpp"

namespace peglab {

void register_builtin_backends(Registry<BackendEntry>& registry);

}  // namespace peglab
