#pragma once

#include "peglab/core/registry.hpp"
#include "peglab/learners/learner.hpp"

namespace peglab {

/// Registers "fd", "pi2" and "reinforce", each made from its ParamSet and a LearnerSetup
/// (initial theta, PI^2 groups, the learner's stream key). Parameters (`peglab list
/// --params`): fd: learning_rate, delta, rollouts_per_estimate, perturbation,
/// perturbation_count, divergence_penalty; reinforce: learning_rate, batch_size, baseline;
/// pi2: batch_size, h, control_cost.
void register_builtin_learners(Registry<LearnerEntry>& registry);

}  // namespace peglab
