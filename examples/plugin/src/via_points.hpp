#pragma once
// via_points: a learnable policy of the example plugin, to show that a plugin's policy is
// learned like a built-in one (peglab/core/policy.hpp's Learnable).
//
// A PD controller tracks a reference pose that moves through `points` via points, evenly
// spaced in time, from the start pose s0 to the goal g, reached at `reach` of the horizon:
//
//   a_d = -K (s_d - r_d(t)) - D v_d,   r(t) = sum_j w_j(t) q_j   (q_0 = s0, q_{n+1} = g)
//
// with w_j the hat functions of piecewise-linear interpolation over the knots t_j =
// j reach T / (n + 1). theta is the via points' coordinates on the learned DOFs (`dofs`,
// n numbers per DOF, DOF-major); the other DOFs' via points lie on the straight line from
// s0 to g, as does theta_0. Exploration (for REINFORCE): a ~ N(mu, sigma^2 I) on the learned
// DOFs, whose score is sum_t K w_j(t) eps_{t,d} / sigma^2. Cost: the seed's eq. 2-3 (or the
// task's declared state costs).

#include "peglab/core/policy.hpp"

namespace peglab_example {

peglab::PolicyEntry via_points_policy();

}  // namespace peglab_example
