#include "peglab/policies/costs.hpp"

#include <cmath>

namespace peglab {

Eigen::VectorXd dof_distance_costs(const Trajectory& trajectory, const State& goal,
                                   const std::vector<Dof>& dofs, double q_weight) {
  Eigen::VectorXd q(trajectory.steps + 1);
  for (int t = 0; t <= trajectory.steps; ++t) {
    const State& s = trajectory.states[static_cast<std::size_t>(t)];
    double sum = 0.0;
    for (Dof d : dofs) sum += std::abs(s[static_cast<int>(d)] - goal[static_cast<int>(d)]);
    q[t] = q_weight * sum;
  }
  return q;
}

double action_exploration_control_cost(const Eigen::VectorXd& theta, double control_cost,
                                       int steps) {
  return steps * control_cost * theta.squaredNorm();
}

double parameter_exploration_control_cost(const Eigen::VectorXd& theta,
                                          const Eigen::MatrixXd& noise, double control_cost) {
  double sum = 0.0;
  for (Eigen::Index t = 0; t < noise.rows(); ++t) {
    sum += (theta + noise.row(t).transpose()).squaredNorm();
  }
  return control_cost * sum;
}

}  // namespace peglab
