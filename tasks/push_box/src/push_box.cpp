#include "peglab/tasks/push_box.hpp"

namespace peglab {

PushBoxTask::PushBoxTask(double goal_x, double mass) : mass_(mass) {
  episode_.goal << goal_x, 0.0, 0.0, 0.0, 0.0, 0.0;
  episode_.horizon = 200;  // 20 s at the default 0.1 s control period
}

BodyId PushBoxTask::build(World& world) const {
  BodyDef box;
  box.name = "box";
  box.shape = BoxShape{0.5, 0.5};  // half extents [m]
  box.mass = mass_;
  return world.add_body(box);  // the actuated body
}

bool PushBoxTask::success(const Trajectory& rollout) const {
  return pose_distance(rollout.final_state()) < 0.1;
}

TaskEntry push_box_task() {
  TaskEntry e;
  e.name = "push_box";
  e.description = "push a unit box to x = goal_x (the in-tree example task, README)";
  e.params = {real_param("goal_x", 2.0, -10.0, 10.0, "goal x [m]"),
              real_param("mass", 1.0, 0.01, 100.0, "box mass [kg]")};
  e.make = [](const ParamSet& p) -> std::unique_ptr<Task> {
    return std::make_unique<PushBoxTask>(p.real("goal_x"), p.real("mass"));
  };
  return e;
}

}  // namespace peglab
