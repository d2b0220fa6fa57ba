#pragma once
// How the built-in DMP and linear Gaussian policies are learned (peglab/core/policy.hpp's
// Learnable): their parameter vectors, exploration per learner need, and learning costs.
//
//   dmp              theta = the forcing weights of the DOFs in `learned_dofs`, p each
//                    (samples.hpp); exploration from the learner's need: parameter space
//                    (eq. 8) for PI^2, action space (eq. 13) for REINFORCE, none for the
//                    cost-only learners (which perturb theta themselves); a DOF that is not
//                    learned runs its deterministic DMP. Cost eq. 11-12 with parameter
//                    exploration, eq. 16-17 otherwise, from [cost] state_cost (Q),
//                    control_cost (R) and terminal_cost.
//   linear_gaussian  theta = Theta row-major (18 numbers), from the PD gains; noise with the
//                    policy's variance for REINFORCE (the score), none for cost-only
//                    learners; it cannot give parameter-space records (PI^2). Cost eq. 2-3.
// Either cost is replaced by the task's declared state costs when it has them
// (Task::state_cost), the control terms staying the learner's.

#include <string>
#include <vector>

#include "peglab/core/policy.hpp"
#include "peglab/core/types.hpp"

namespace peglab {

Learnable dmp_learnable();
Learnable linear_gaussian_learnable();

/// The DOFs a list of names ("x", "y", "theta") stands for, in its order; ParamError on
/// `key` for an unknown name or a name given twice.
std::vector<Dof> dofs_from_names(const std::vector<std::string>& names, const std::string& key);
/// "x", "y" or "theta".
const char* dof_name(Dof dof);

}  // namespace peglab
