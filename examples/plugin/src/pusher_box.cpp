// pusher_box: a pusher (the actuated body) pushes a box along a floor, under gravity and
// friction, until the box rests at x = goal_x. It uses every part of the task API that a
// one-body task leaves at its default:
//   tracked_bodies()  records the box beside the pusher;
//   observe()         policies see the box's position and speed along the floor,
//                     (x_box, 0, 0, vx_box, 0, 0), with goal (goal_x, 0, ...): nothing steers
//                     the pusher's height or heading (a PD term on a heading, held for a
//                     0.1 s control period, spins the light pusher: tried, it diverges);
//   success()         tests the box: within 5 cm and 0.05 rad of its goal pose, nearly at
//                     rest;
//   state_cost()      q_t = ||b_t - b*||^2 + pusher_speed_cost ||pusher velocity_t||^2, and
//                     at the last step T also final_cost ||b_T - b*||^2, with b the box's
//                     state and b* its goal at rest (the seed's eq. 2-3 on the box, a price
//                     on a wild pusher, and a weight on where the box ends: without it the
//                     sum over time is least for a box that stops short of the goal).
#include "pusher_box.hpp"

#include <cmath>

namespace peglab_example {
namespace {

using namespace peglab;

constexpr double kPusherHalf = 0.1;  // [m]
constexpr double kBoxHalf = 0.25;    // [m]
constexpr double kStartGap = 0.15;   // [m] between pusher and box at the start

class PusherBox final : public Task {
 public:
  PusherBox(double goal_x, double friction, double pusher_speed_cost, double final_cost)
      : friction_(friction), pusher_speed_cost_(pusher_speed_cost), final_cost_(final_cost) {
    episode_.gravity = {0.0, -9.81};
    episode_.horizon = 60;   // 6 s at 0.1 s
    episode_.substeps = 32;  // as corner_box; examples/plugin/README.md has the refine study
    // initial_state is observe() of the bodies as defined (check_task_scene checks it)
    episode_.initial_state << box_start_x(), 0.0, 0.0, 0.0, 0.0, 0.0;
    episode_.goal << goal_x, 0.0, 0.0, 0.0, 0.0, 0.0;
    box_goal_ << goal_x, kBoxHalf, 0.0, 0.0, 0.0, 0.0;
    episode_.position_bound = 100.0;
    episode_.angle_bound = 100.0;
    episode_.speed_bound = 100.0;
  }
  const EpisodeSpec& episode() const override { return episode_; }

  BodyId build(World& world) const override {
    BodyDef floor;
    floor.name = "floor";
    floor.type = BodyType::fixed;
    floor.shape = BoxShape{6.0, 0.5};
    floor.pose = Pose{2.0, -0.5, 0.0};  // top face at y = 0
    floor.friction = friction_;
    world.add_body(floor);
    // a stop behind the pusher, leaning back 0.3 rad (fixed bodies may take any pose), so
    // that a policy pulling back hard meets it instead of leaving the floor
    BodyDef stop = floor;
    stop.name = "back_stop";
    stop.shape = BoxShape{0.05, 0.5};
    stop.pose = Pose{-0.5, 0.45, 0.3};
    world.add_body(stop);
    BodyDef box;
    box.name = "box";
    box.shape = BoxShape{kBoxHalf, kBoxHalf};
    box.pose = Pose{box_start_x(), kBoxHalf, 0.0};
    box.mass = 2.0;
    box.friction = friction_;
    world.add_body(box);
    BodyDef pusher = box;
    pusher.name = "pusher";
    pusher.shape = BoxShape{kPusherHalf, kPusherHalf};
    pusher.pose = Pose{0.0, kPusherHalf, 0.0};
    pusher.mass = 1.0;
    return world.add_body(pusher);  // the actuated body
  }

  std::vector<std::string> tracked_bodies() const override { return {"box"}; }
  // bodies[0] is the pusher (actuated), bodies[1] the box (tracked)
  State observe(std::span<const State> bodies) const override {
    const State& box = bodies[1];
    State seen;
    seen << box[0], 0.0, 0.0, box[3], 0.0, 0.0;
    return seen;
  }

  // the box rests within 5 cm and 0.05 rad of its goal pose
  bool success(const Trajectory& rollout) const override {
    const State box = rollout.body(rollout.steps, 1);
    return std::hypot(box[0] - box_goal_[0], box[1] - box_goal_[1]) < 0.05 &&
           std::abs(box[2]) < 0.05 && box.tail<3>().norm() < 0.05;
  }

  std::optional<double> state_cost(const Trajectory& rollout, int t) const override {
    const State& box = rollout.body(t, 1);
    const State& pusher = rollout.body(t, 0);
    const double error = (box - box_goal_).squaredNorm();
    return error + pusher_speed_cost_ * pusher.tail<3>().squaredNorm() +
           (t == rollout.steps ? final_cost_ * error : 0.0);
  }

 private:
  static double box_start_x() { return kPusherHalf + kStartGap + kBoxHalf; }
  EpisodeSpec episode_;
  State box_goal_ = State::Zero();  // the box at rest at x = goal_x on the floor
  double friction_;
  double pusher_speed_cost_;
  double final_cost_;
};

}  // namespace

TaskEntry pusher_box_task() {
  TaskEntry task;
  task.name = "pusher_box";
  task.description =
      "a pusher pushes a box along a floor to x = goal_x; policies see the box (example "
      "plugin: a task with several bodies)";
  task.params = {
      real_param("goal_x", 2.0, 1.0, 5.0, "where the box should rest [m]"),
      real_param("friction", 0.5, 0.0, 2.0, "friction of floor, box and pusher"),
      real_param("pusher_speed_cost", 0.1, 0.0, 1e3,
                 "weight of the pusher's squared speed in the state cost"),
      real_param("final_cost", 1000.0, 0.0, 1e6, "extra weight of the box's last squared error")};
  task.make = [](const ParamSet& p) -> std::unique_ptr<Task> {
    return std::make_unique<PusherBox>(p.real("goal_x"), p.real("friction"),
                                       p.real("pusher_speed_cost"), p.real("final_cost"));
  };
  return task;
}

}  // namespace peglab_example
