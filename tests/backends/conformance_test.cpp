// The backend conformance suite: one set of cases, run against every built backend
// (ctest names each case <case>_<backend>). Tolerances are stated per case; where a
// backend needs a looser one, it comes from that backend's declared Capabilities.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "conformance.hpp"
#include "peglab/backends/builtin.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/policies/dmp.hpp"
#include "peglab/tasks/peg_insertion.hpp"

namespace peglab {
namespace {

const BackendEntry& backend() {
  static Registry<BackendEntry> registry = [] {
    Registry<BackendEntry> r{"backend"};
    register_builtin_backends(r);
    return r;
  }();
  return registry.at(conformance::g_backend);
}

std::unique_ptr<World> make_world() { return backend().create(); }

}  // namespace

const BackendEntry& conformance::backend_entry() { return backend(); }
std::unique_ptr<World> conformance::new_world() { return make_world(); }

std::unique_ptr<World> make_world_for_validation() { return make_world(); }

namespace {}  // namespace

BodyDef free_box(double mass) {
  BodyDef def;
  def.name = "box";
  def.shape = BoxShape{0.5, 0.25};
  def.mass = mass;
  return def;
}

namespace {

bool bit_equal(const State& a, const State& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 6) == 0;
}

// Semi-implicit Euler, which every engine here uses, is first order: after n steps of
// dt under constant acceleration a its position differs from a t^2 / 2 by a t dt / 2.
// Float engines add about 1e-4 relative rounding on top.
double integration_tolerance(double accel, double t, double dt) {
  return std::abs(accel) * t * dt / 2.0 * 1.01 + 1e-4 * std::abs(accel) * t * t / 2.0;
}

}  // namespace

TEST_CASE("free_body_under_constant_force_follows_F_t2_over_2m") {
  auto world = make_world();
  const double mass = 2.0, dt = 0.01, fx = 3.0, fy = -2.0;
  const BodyId id = world->add_body(free_box(mass));
  const int n = 100;
  for (int i = 0; i < n; ++i) {
    world->apply_wrench(id, Wrench{fx, fy, 0.0});
    world->step(dt);
  }
  const double t = n * dt;
  const Pose p = world->pose(id);
  const Twist v = world->velocity(id);
  CHECK(std::abs(p.x - fx * t * t / (2 * mass)) <= integration_tolerance(fx / mass, t, dt));
  CHECK(std::abs(p.y - fy * t * t / (2 * mass)) <= integration_tolerance(fy / mass, t, dt));
  // velocity is exact for any Euler scheme under constant force
  CHECK(v.vx == doctest::Approx(fx * t / mass).epsilon(1e-5));
  CHECK(v.vy == doctest::Approx(fy * t / mass).epsilon(1e-5));
  CHECK(std::abs(p.theta) < 1e-9);
}

TEST_CASE("free_body_under_constant_torque_follows_tau_t2_over_2I") {
  auto world = make_world();
  const double mass = 2.0, dt = 0.01, torque = 0.5;
  const BodyDef def = free_box(mass);
  const double inertia = box_inertia(def.shape, mass);
  const BodyId id = world->add_body(def);
  const int n = 100;
  for (int i = 0; i < n; ++i) {
    world->apply_wrench(id, Wrench{0.0, 0.0, torque});
    world->step(dt);
  }
  const double t = n * dt;
  const double accel = torque / inertia;
  CHECK(std::abs(world->pose(id).theta - accel * t * t / 2) <= integration_tolerance(accel, t, dt));
  CHECK(world->velocity(id).omega == doctest::Approx(accel * t).epsilon(1e-5));
  CHECK(std::abs(world->pose(id).x) < 1e-9);
}

TEST_CASE("angle_is_unwrapped_over_several_turns") {
  auto world = make_world();
  const double mass = 2.0, dt = 0.01, torque = 2.0;
  const BodyDef def = free_box(mass);
  const double accel = torque / box_inertia(def.shape, mass);
  const BodyId id = world->add_body(def);
  double previous = world->pose(id).theta;
  bool monotone = true;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    world->apply_wrench(id, Wrench{0.0, 0.0, torque});
    world->step(dt);
    const double theta = world->pose(id).theta;
    if (!(theta > previous)) monotone = false;
    previous = theta;
  }
  const double t = n * dt;
  CHECK(monotone);
  CHECK(previous > 6 * 2 * std::numbers::pi);  // several full turns
  CHECK(std::abs(previous - accel * t * t / 2) <= integration_tolerance(accel, t, dt));
}

TEST_CASE("wrench_lasts_exactly_one_step") {
  auto world = make_world();
  const double mass = 2.0, dt = 0.01;
  const BodyDef def = free_box(mass);
  const BodyId id = world->add_body(def);
  world->apply_wrench(id, Wrench{1.0, -0.5, 0.3});
  world->step(dt);
  const Twist after_one = world->velocity(id);
  CHECK(after_one.vx == doctest::Approx(1.0 * dt / mass).epsilon(1e-5));
  CHECK(after_one.vy == doctest::Approx(-0.5 * dt / mass).epsilon(1e-5));
  CHECK(after_one.omega == doctest::Approx(0.3 * dt / box_inertia(def.shape, mass)).epsilon(1e-5));
  world->step(dt);
  world->step(dt);
  const Twist after_three = world->velocity(id);
  // no force in steps two and three: the velocity does not change (no damping either)
  CHECK(std::abs(after_three.vx - after_one.vx) <= 1e-7 * std::abs(after_one.vx));
  CHECK(std::abs(after_three.vy - after_one.vy) <= 1e-7 * std::abs(after_one.vy));
  CHECK(std::abs(after_three.omega - after_one.omega) <= 1e-7 * std::abs(after_one.omega));
}

TEST_CASE("gravity_is_zero_by_default_and_settable") {
  auto world = make_world();
  const BodyId id = world->add_body(free_box(1.0));
  world->step(0.01);
  CHECK(world->velocity(id).vy == 0.0);
  world->set_gravity(Vec2{0.0, -9.81});
  for (int i = 0; i < 100; ++i) world->step(0.01);
  CHECK(world->velocity(id).vy == doctest::Approx(-9.81).epsilon(1e-5));
}

TEST_CASE("body_pushed_into_a_static_box_stops_at_its_face") {
  auto world = make_world();
  BodyDef wall;
  wall.name = "wall";
  wall.type = BodyType::fixed;
  wall.shape = BoxShape{0.5, 2.0};
  wall.pose = Pose{2.0, 0.0, 0.0};  // face at x = 1.5
  world->add_body(wall);
  BodyDef box = free_box(1.0);
  box.shape = BoxShape{0.5, 0.5};
  const BodyId id = world->add_body(box);
  for (int i = 0; i < 300; ++i) {
    world->apply_wrench(id, Wrench{5.0, 0.0, 0.0});
    world->step(0.01);
  }
  const Capabilities& caps = world->capabilities();
  const double gap = 1.5 - (world->pose(id).x + 0.5);
  INFO("gap between the box and the wall face: " << gap << " m; skin " << caps.contact_skin
                                                 << ", tolerance " << caps.position_tolerance);
  CHECK(gap >= -caps.position_tolerance - 1e-6);
  CHECK(gap <= caps.contact_skin + caps.position_tolerance + 1e-6);
  CHECK(std::abs(world->velocity(id).vx) < 0.05);
  const ContactSummary contacts = world->contact_summary();
  CHECK(contacts.count >= 1);
  if (caps.reports_penetration) CHECK(contacts.max_penetration <= caps.position_tolerance + 1e-6);
  std::vector<ContactPoint> points;
  world->contacts(points);
  REQUIRE(points.size() == static_cast<std::size_t>(contacts.count));
  for (const ContactPoint& p : points) {
    CHECK(p.point.x == doctest::Approx(1.5).epsilon(0.02));
    CHECK(std::abs(std::abs(p.normal.x) - 1.0) < 1e-3);
  }
}

TEST_CASE("box_enters_a_slot_only_slightly_wider_than_itself") {
  // The bodies' surfaces are the defined boxes on every engine: a 1 m wide box pushed
  // down into a slot 1.03 m wide (0.015 m each side, less than the 0.02 m that two
  // Box2D skins of 0.01 m would keep) reaches the floor, centred, without touching the
  // walls. The peg task's 0.05 m clearance depends on this.
  auto world = make_world();
  const double slot = 1.03, floor_y = -3.0;
  for (const double side : {-1.0, 1.0}) {
    BodyDef wall;
    wall.name = side < 0 ? "left" : "right";
    wall.type = BodyType::fixed;
    wall.shape = BoxShape{1.0, 1.5};
    wall.pose = Pose{side * (slot / 2 + 1.0), floor_y + 1.5, 0.0};
    world->add_body(wall);
  }
  BodyDef floor;
  floor.name = "floor";
  floor.type = BodyType::fixed;
  floor.shape = BoxShape{3.0, 0.5};
  floor.pose = Pose{0.0, floor_y - 0.5, 0.0};
  world->add_body(floor);
  BodyDef box = free_box(1.0);
  box.shape = BoxShape{0.5, 0.5};
  box.pose = Pose{0.0, 1.0, 0.0};
  const BodyId id = world->add_body(box);
  int wall_contacts = 0;
  for (int i = 0; i < 400; ++i) {
    world->apply_wrench(id, Wrench{0.0, -2.0, 0.0});
    world->step(0.01);
    if (world->pose(id).y > floor_y + 0.6) wall_contacts += world->contact_summary().count;
  }
  const Pose p = world->pose(id);
  const Capabilities& caps = world->capabilities();
  INFO("final pose " << p.x << ", " << p.y << ", " << p.theta);
  CHECK(wall_contacts == 0);  // it never touched a wall on the way down
  CHECK(std::abs(p.x) < 1e-6);
  CHECK(std::abs(p.theta) < 1e-6);
  // resting on the floor: its bottom at floor_y within the engine's skin and tolerance
  const double gap = (p.y - 0.5) - floor_y;
  CHECK(gap >= -caps.position_tolerance - 1e-6);
  CHECK(gap <= caps.contact_skin + caps.position_tolerance + 1e-6);
}

TEST_CASE("boxes_below_the_declared_minimum_size_are_refused") {
  auto world = make_world();
  const double least = world->capabilities().min_half_extent;
  BodyDef small = free_box(1.0);
  small.shape = BoxShape{std::max(least, 1e-3), 0.5};  // the least declared size is taken
  CHECK_NOTHROW(world->add_body(small));
  if (least > 0.0) {
    small.name = "smaller";
    small.shape = BoxShape{0.5, 0.9 * least};
    CHECK_THROWS_AS(world->add_body(small), InputError);
  }
}

TEST_CASE("friction_combines_as_the_geometric_mean") {
  // a box pressed onto a floor by N and pushed along it by T slides iff T > mu N,
  // with mu = sqrt(f_box f_floor) = sqrt(0.5 * 0.2)
  const double mu = combined_friction(0.5, 0.2);
  CHECK(mu == doctest::Approx(std::sqrt(0.1)));
  const double normal = 10.0, mass = 1.0, dt = 0.01;
  for (double ratio : {0.7, 1.5}) {
    CAPTURE(ratio);
    auto world = make_world();
    BodyDef floor;
    floor.name = "floor";
    floor.type = BodyType::fixed;
    floor.shape = BoxShape{20.0, 0.5};
    floor.pose = Pose{0.0, -0.5, 0.0};
    floor.friction = 0.2;
    world->add_body(floor);
    BodyDef box = free_box(mass);
    box.shape = BoxShape{0.5, 0.5};
    box.pose = Pose{0.0, 0.5 + world->capabilities().contact_skin / 2, 0.0};
    box.friction = 0.5;
    const BodyId id = world->add_body(box);
    for (int i = 0; i < 50; ++i) {  // settle onto the floor
      world->apply_wrench(id, Wrench{0.0, -normal, 0.0});
      world->step(dt);
    }
    const double x0 = world->pose(id).x;
    const int n = 100;
    for (int i = 0; i < n; ++i) {
      world->apply_wrench(id, Wrench{ratio * mu * normal, -normal, 0.0});
      world->step(dt);
    }
    const double expected_v = ratio > 1.0 ? (ratio - 1.0) * mu * normal / mass * n * dt : 0.0;
    INFO("vx " << world->velocity(id).vx << ", moved " << world->pose(id).x - x0);
    CHECK(world->velocity(id).vx == doctest::Approx(expected_v).epsilon(0.03).scale(1.0));
    if (ratio < 1.0) CHECK(std::abs(world->pose(id).x - x0) < 0.01);
  }
}

TEST_CASE("reset_restores_the_initial_state_and_replays_bit_identically") {
  auto world = make_world();
  BodyDef wall;
  wall.name = "wall";
  wall.type = BodyType::fixed;
  wall.shape = BoxShape{0.5, 2.0};
  wall.pose = Pose{2.0, 0.0, 0.0};
  world->add_body(wall);
  BodyDef box = free_box(1.0);
  box.pose = Pose{0.0, 0.3, 0.2};
  box.velocity = Twist{0.5, 0.0, 0.1};
  const BodyId id = world->add_body(box);
  auto run = [&] {
    std::vector<State> states;
    for (int i = 0; i < 200; ++i) {
      world->apply_wrench(id, Wrench{4.0, 0.5, 0.2});
      world->step(0.01);
      states.push_back(make_state(world->pose(id), world->velocity(id)));
    }
    return states;
  };
  const std::vector<State> first = run();
  CHECK(world->contact_summary().count > 0);  // the replay must cover contacts
  world->reset();
  const Pose p = world->pose(id);
  const Twist v = world->velocity(id);
  const double float_eps = world->capabilities().double_precision ? 0.0 : 1e-7;
  CHECK(std::abs(p.x - 0.0) <= float_eps);
  CHECK(std::abs(p.y - 0.3) <= float_eps);
  CHECK(std::abs(p.theta - 0.2) <= float_eps);
  CHECK(std::abs(v.vx - 0.5) <= float_eps);
  CHECK(std::abs(v.omega - 0.1) <= float_eps);
  CHECK(world->contact_summary().count == 0);
  const std::vector<State> second = run();
  REQUIRE(world->capabilities().exact_reset);
  bool identical = true;
  for (std::size_t i = 0; i < first.size(); ++i)
    identical = identical && bit_equal(first[i], second[i]);
  CHECK(identical);
}

namespace {

struct PegRun {
  Trajectory trajectory;
  bool success = false;
};

PegRun run_peg(const PegInsertionTask& task, RolloutRunner& runner, double theta_y,
               double theta_theta) {
  DmpConfig config;
  config.weights = {std::vector<double>{0.0}, std::vector<double>{theta_y},
                    std::vector<double>{theta_theta}};
  DmpPolicy policy(config);
  RandomStream rng(StreamKey{1, 0, 0, 0});
  PegRun out;
  runner.run(policy, rng, out.trajectory);
  out.success = !out.trajectory.diverged && task.success(out.trajectory);
  return out;
}

}  // namespace

TEST_CASE("peg_calibration_pd_alone_jams_at_the_slot_mouth") {
  const PegInsertionTask task{PegInsertionConfig{}};
  RolloutRunner runner(make_world(), task);
  const PegRun pd = run_peg(task, runner, 0.0, 0.0);
  const State& s = pd.trajectory.final_state();
  INFO("final x " << s[0] << ", y " << s[1] << ", theta " << s[2]);
  CHECK_FALSE(pd.success);
  CHECK_FALSE(pd.trajectory.diverged);
  // jammed at the mouth: the lower end rests near the top of the walls, not inside
  CHECK(task.lower_end(s).y > task.mouth_y() - 0.5);
  CHECK(pd.trajectory.contacts.back().count > 0);
}

TEST_CASE("peg_calibration_documented_forcing_inserts") {
  // docs/task.md "Calibration": theta_y = 1.5 (slowing the descent so the rotation settles)
  const PegInsertionTask task{PegInsertionConfig{}};
  RolloutRunner runner(make_world(), task);
  const PegRun forced = run_peg(task, runner, 1.5, 0.0);
  const State& s = forced.trajectory.final_state();
  INFO("final x " << s[0] << ", y " << s[1] << ", theta " << s[2]);
  CHECK(forced.success);
}

TEST_CASE("same_peg_episode_twice_is_bit_identical") {
  const PegInsertionTask task{PegInsertionConfig{}};
  RolloutRunner runner(make_world(), task);
  const PegRun a = run_peg(task, runner, 1.0, -0.2);
  const PegRun b = run_peg(task, runner, 1.0, -0.2);
  RolloutRunner fresh(make_world(), task);
  const PegRun c = run_peg(task, fresh, 1.0, -0.2);
  REQUIRE(a.trajectory.steps == b.trajectory.steps);
  REQUIRE(a.trajectory.steps == c.trajectory.steps);
  bool same_after_reset = true, same_as_fresh = true;
  for (int t = 0; t <= a.trajectory.steps; ++t) {
    const auto i = static_cast<std::size_t>(t);
    same_after_reset =
        same_after_reset && bit_equal(a.trajectory.states[i], b.trajectory.states[i]);
    same_as_fresh = same_as_fresh && bit_equal(a.trajectory.states[i], c.trajectory.states[i]);
  }
  CHECK(same_after_reset);
  CHECK(same_as_fresh);
  int contact_steps = 0;
  for (const ContactSummary& cs : a.trajectory.contacts) contact_steps += cs.count > 0;
  CHECK(contact_steps > 0);
}

}  // namespace peglab

namespace peglab {

TEST_CASE("bad_body_definitions_are_refused") {
  auto world = make_world_for_validation();
  BodyDef flat = free_box(1.0);
  flat.shape.half_height = 0.0;
  CHECK_THROWS_AS(world->add_body(flat), InputError);
  BodyDef massless = free_box(0.0);
  CHECK_THROWS_AS(world->add_body(massless), InputError);
  BodyDef nan_pose = free_box(1.0);
  nan_pose.pose.x = std::nan("");
  CHECK_THROWS_AS(world->add_body(nan_pose), InputError);
  BodyDef slippery = free_box(1.0);
  slippery.friction = -0.1;
  CHECK_THROWS_AS(world->add_body(slippery), InputError);
  CHECK(world->body_count() == 0);
}

}  // namespace peglab
