#pragma once
// The seed's cost functions as small functions of a trajectory (the learners see only the
// numbers they return). The squared-distance cost of eq. 2-3 is core's
// squared_distance_cost(trajectory, goal).
//
// For the DMP (eq. 11-12 with parameter exploration, eq. 16-17 with action exploration):
//
//   q_t = Q sum_{d in dofs} |s_{t,d} - g_d|                       (eq. 12, 17)
//   C   = sum_{t=0}^{T} q_t + sum_{t=0}^{T-1} (theta + eps_t)^T R (theta + eps_t)   (eq. 11)
//   C   = sum_{t=0}^{T} q_t + T theta^T R theta                       (eq. 16)
//
// where T is the number of control steps run, theta (and eps_t) are the learned weights,
// and R = control_cost * I. The seed sums c_t over t = 0..T; the control term exists only
// for the T steps that take an action, so it is summed over t = 0..T-1.

#include <Eigen/Core>
#include <vector>

#include "peglab/core/rollout.hpp"
#include "peglab/core/types.hpp"

namespace peglab {

/// q_t = q_weight sum_{d in dofs} |s_{t,d} - g_d| for t = 0..steps (steps + 1 values).
Eigen::VectorXd dof_distance_costs(const Trajectory& trajectory, const State& goal,
                                   const std::vector<Dof>& dofs, double q_weight);

/// The control term of eq. 16: steps * control_cost * ||theta||^2.
double action_exploration_control_cost(const Eigen::VectorXd& theta, double control_cost,
                                       int steps);

/// The control term of eq. 11: sum_t control_cost * ||theta + eps_t||^2, eps_t the rows of
/// noise (T x n).
double parameter_exploration_control_cost(const Eigen::VectorXd& theta,
                                          const Eigen::MatrixXd& noise, double control_cost);

}  // namespace peglab
