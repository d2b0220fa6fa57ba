#include "peglab/core/task.hpp"

#include <fmt/format.h>

#include <cmath>

#include "peglab/core/errors.hpp"
#include "peglab/core/rollout.hpp"

namespace peglab {

double Task::pose_distance(const State& s) const {
  return (s.head<3>() - episode().goal.head<3>()).norm();
}

std::optional<double> Task::state_cost(const Trajectory&, int) const { return std::nullopt; }

std::optional<Eigen::VectorXd> declared_state_costs(const Task& task, const Trajectory& rollout) {
  const std::optional<double> first = task.state_cost(rollout, 0);
  if (!first) return std::nullopt;
  Eigen::VectorXd q(rollout.steps + 1);
  for (int t = 0; t <= rollout.steps; ++t) {
    const std::optional<double> value = t == 0 ? first : task.state_cost(rollout, t);
    if (!value) {
      throw RunError(fmt::format(
          "the task declares a state cost at step 0 but none at step {}: declare it for "
          "every step or for none",
          t));
    }
    // a diverged rollout may end in a non-finite state: it is flagged, and learners
    // exclude it, so only a finished rollout's cost must be finite
    if (*value < 0.0 || (!std::isfinite(*value) && !rollout.diverged)) {
      throw RunError(
          fmt::format("the task's state cost at step {} is {}: it must be finite and "
                      ">= 0",
                      t, *value));
    }
    q[t] = *value;
  }
  return q;
}

double reported_cost(const Task& task, const Trajectory& rollout) {
  if (const std::optional<Eigen::VectorXd> q = declared_state_costs(task, rollout)) return q->sum();
  return squared_distance_cost(rollout, task.episode().goal);
}

}  // namespace peglab
