#pragma once
// The smallest built-in task (docs/plugins.md "Adding a task"): a unit box on a frictionless table,
// pushed from the origin to x = goal_x. Its only body is the controlled one.

#include "peglab/core/task.hpp"

namespace peglab {

class PushBoxTask final : public Task {
 public:
  PushBoxTask(double goal_x, double mass);
  const EpisodeSpec& episode() const override { return episode_; }
  BodyId build(World& world) const override;
  /// The pose ends within 0.1 of the goal.
  bool success(const Trajectory& rollout) const override;

 private:
  EpisodeSpec episode_;
  double mass_;
};

/// The registry entry: name "push_box", parameters goal_x and mass.
TaskEntry push_box_task();

}  // namespace peglab
