#pragma once

#include "peglab/core/policy.hpp"
#include "peglab/core/registry.hpp"
#include "peglab/policies/dmp.hpp"

namespace peglab {

/// The DmpConfig of the "dmp" entry's parameters (one basis function per DOF).
DmpConfig dmp_config_from(const ParamSet& params);

/// Registers "pd" and "dmp".
void register_builtin_policies(Registry<PolicyEntry>& registry);

}  // namespace peglab
