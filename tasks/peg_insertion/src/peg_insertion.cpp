#include "peglab/tasks/peg_insertion.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "peglab/core/errors.hpp"

namespace peglab {

PegInsertionTask::PegInsertionTask(const PegInsertionConfig& c) : config_(c) {
  if (c.peg_width >= c.slot_width) {
    throw InputError("task 'peg_insertion': peg_width must be smaller than slot_width");
  }
  if (c.peg_width > c.peg_length) {
    throw InputError("task 'peg_insertion': peg_width must not exceed peg_length");
  }
  // A physics step the task cannot be resolved with is refused: the peg reaches the wall
  // at about 5-7 m/s, so a step longer than clearance / (5 m/s) (10 ms by default; the
  // seed's own step is 5 ms) moves it further than the gap it must find, and which
  // contacts happen is decided by the step (a 1 s step "inserts" on Box2D)
  const double clearance = 0.5 * (c.slot_width - c.peg_width);
  const double largest_dt = clearance / kImpactSpeedScale;
  if (c.control_period / c.substeps > largest_dt * (1.0 + 1e-12)) {
    throw InputError(fmt::format(
        "task 'peg_insertion': the physics step control_period / substeps = {} / {} = {:.4g} s "
        "is coarser than the {:.4g} s the task can resolve (clearance {:.4g} m / {} m/s): raise "
        "substeps",
        c.control_period, c.substeps, c.control_period / c.substeps, largest_dt, clearance,
        kImpactSpeedScale));
  }
  episode_.initial_state << c.start_x, c.start_y, c.start_theta, 0.0, 0.0, 0.0;
  episode_.goal << c.goal_x, c.goal_y, c.goal_theta, 0.0, 0.0, 0.0;
  episode_.horizon = c.horizon;
  episode_.control_period = c.control_period;
  episode_.substeps = c.substeps;
  episode_.gravity = Vec2{0.0, 0.0};
  episode_.clearance = 0.5 * (c.slot_width - c.peg_width);
  episode_.position_bound = c.position_bound;
  episode_.speed_bound = c.speed_bound;
  episode_.angle_bound = 1000.0;  // many turns is odd but not a blow-up
}

BodyId PegInsertionTask::build(World& world) const {
  const PegInsertionConfig& c = config_;
  const double half_slot = 0.5 * c.slot_width;
  const double floor_thickness = 1.0;

  // two wall blocks either side of the slot, and a floor under slot and walls
  for (double side : {-1.0, 1.0}) {
    BodyDef wall;
    wall.name = side < 0 ? "left_wall" : "right_wall";
    wall.type = BodyType::fixed;
    wall.shape = BoxShape{0.5 * c.wall_width, 0.5 * c.slot_depth};
    wall.pose =
        Pose{side * (half_slot + 0.5 * c.wall_width), c.slot_floor_y + 0.5 * c.slot_depth, 0.0};
    wall.friction = c.wall_friction;
    wall.restitution = c.restitution;
    world.add_body(wall);
  }
  BodyDef floor;
  floor.name = "slot_floor";
  floor.type = BodyType::fixed;
  floor.shape = BoxShape{half_slot + c.wall_width, 0.5 * floor_thickness};
  floor.pose = Pose{0.0, c.slot_floor_y - 0.5 * floor_thickness, 0.0};
  floor.friction = c.wall_friction;
  floor.restitution = c.restitution;
  world.add_body(floor);

  BodyDef peg;
  peg.name = "peg";
  peg.type = BodyType::dynamic;
  peg.shape = BoxShape{0.5 * c.peg_length, 0.5 * c.peg_width};
  peg.pose = Pose{c.start_x, c.start_y, c.start_theta};
  peg.mass = c.peg_mass;
  peg.friction = c.peg_friction;
  peg.restitution = c.restitution;
  return world.add_body(peg);
}

Vec2 PegInsertionTask::lower_end(const State& s) const {
  const double half = 0.5 * config_.peg_length;
  const double ux = std::cos(s[2]) * half;
  const double uy = std::sin(s[2]) * half;
  return uy <= 0.0 ? Vec2{s[0] + ux, s[1] + uy} : Vec2{s[0] - ux, s[1] - uy};
}

bool PegInsertionTask::inside_slot(Vec2 p) const {
  return std::abs(p.x) < 0.5 * config_.slot_width && p.y < mouth_y();
}

bool PegInsertionTask::success(const Trajectory& rollout) const {
  return success_at(rollout.final_state());
}

bool PegInsertionTask::success_at(const State& s) const {
  return pose_distance(s) < config_.success_distance && inside_slot(lower_end(s));
}

std::vector<ParamSpec> peg_insertion_params() {
  const PegInsertionConfig d;
  constexpr double pi = std::numbers::pi;
  return {
      real_param("peg_length", d.peg_length, 0.1, 20.0, "peg length along its long axis [m]"),
      real_param("peg_width", d.peg_width, 0.05, 10.0, "peg width [m], < slot_width"),
      real_param("peg_mass", d.peg_mass, 1e-3, 1e3, "peg mass [kg]"),
      real_param("peg_friction", d.peg_friction, 0.0, 2.0, "peg Coulomb friction coefficient"),
      real_param("wall_friction", d.wall_friction, 0.0, 2.0,
                 "slot wall and floor Coulomb friction coefficient"),
      real_param("restitution", d.restitution, 0.0, 1.0, "restitution of every body"),
      real_param("slot_width", d.slot_width, 0.1, 20.0, "inner width of the slot [m]"),
      real_param("slot_depth", d.slot_depth, 0.1, 20.0, "depth of the slot, floor to mouth [m]"),
      real_param("slot_floor_y", d.slot_floor_y, -100.0, 100.0, "y of the slot floor [m]"),
      real_param("wall_width", d.wall_width, 0.5, 50.0, "width of each wall block [m]"),
      real_param("start_x", d.start_x, -50.0, 50.0, "initial peg x [m]"),
      real_param("start_y", d.start_y, -50.0, 50.0, "initial peg y [m]"),
      real_param("start_theta", d.start_theta, -2 * pi, 2 * pi, "initial peg angle [rad]"),
      real_param("goal_x", d.goal_x, -50.0, 50.0, "goal x [m]"),
      real_param("goal_y", d.goal_y, -50.0, 50.0, "goal y [m]"),
      real_param("goal_theta", d.goal_theta, -2 * pi, 2 * pi, "goal angle [rad]"),
      integer_param("horizon", d.horizon, 1, 100000, "control steps per episode"),
      real_param("control_period", d.control_period, 1e-4, 1.0, "time an action is held [s]"),
      integer_param("substeps", d.substeps, 1, 1000, "physics steps per control step"),
      real_param("success_distance", d.success_distance, 0.0, 100.0,
                 "final goal-pose distance under which the episode succeeds"),
      real_param("position_bound", d.position_bound, 1.0, 1e6,
                 "divergence guard: largest |x|, |y| [m]"),
      real_param("speed_bound", d.speed_bound, 1.0, 1e6,
                 "divergence guard: largest speed [m/s] or angular speed [rad/s]"),
  };
}

PegInsertionConfig peg_insertion_config(const ParamSet& p) {
  PegInsertionConfig c;
  c.peg_length = p.real("peg_length");
  c.peg_width = p.real("peg_width");
  c.peg_mass = p.real("peg_mass");
  c.peg_friction = p.real("peg_friction");
  c.wall_friction = p.real("wall_friction");
  c.restitution = p.real("restitution");
  c.slot_width = p.real("slot_width");
  c.slot_depth = p.real("slot_depth");
  c.slot_floor_y = p.real("slot_floor_y");
  c.wall_width = p.real("wall_width");
  c.start_x = p.real("start_x");
  c.start_y = p.real("start_y");
  c.start_theta = p.real("start_theta");
  c.goal_x = p.real("goal_x");
  c.goal_y = p.real("goal_y");
  c.goal_theta = p.real("goal_theta");
  c.horizon = p.integer("horizon");
  c.control_period = p.real("control_period");
  c.substeps = p.integer("substeps");
  c.success_distance = p.real("success_distance");
  c.position_bound = p.real("position_bound");
  c.speed_bound = p.real("speed_bound");
  return c;
}

TaskEntry peg_insertion_task() {
  TaskEntry e;
  e.name = "peg_insertion";
  e.description = "push a 4 x 1 m peg with (Fx, Fy, torque) into a 1.1 m slot (the seed report)";
  e.params = peg_insertion_params();
  e.make = [](const ParamSet& p) -> std::unique_ptr<Task> {
    return std::make_unique<PegInsertionTask>(peg_insertion_config(p));
  };
  return e;
}

}  // namespace peglab
