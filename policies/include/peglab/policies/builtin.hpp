#pragma once

#include "peglab/core/policy.hpp"
#include "peglab/core/registry.hpp"

namespace peglab {

/// Registers "pd" and "dmp".
void register_builtin_policies(Registry<PolicyEntry>& registry);

}  // namespace peglab
