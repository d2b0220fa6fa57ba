#pragma once

#include "peglab/core/registry.hpp"
#include "peglab/learners/learner.hpp"

namespace peglab {

/// Registers "fd", "reinforce", "pi2", "pibb", "cem" and "cmaes", each made from its
/// ParamSet and a LearnerSetup (initial theta, PI^2 groups, [cost] control_cost, the
/// learner's stream key). Their parameters: `peglab list --params`.
void register_builtin_learners(Registry<LearnerEntry>& registry);

}  // namespace peglab
