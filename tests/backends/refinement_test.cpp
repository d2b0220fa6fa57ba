// Accuracy under a refined physics step, in the manner of Erez, Tassa & Todorov (2015):
// each engine against analytic answers at several step sizes, and against itself on a
// contact scene. Run on every backend like the rest of the conformance suite; the bounds
// are the ones measured on all three engines (docs/physics-step.md), with a margin.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "conformance.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/experiments/refine.hpp"
#include "peglab/policies/dmp.hpp"
#include "peglab/tasks/peg_insertion.hpp"

namespace peglab {
namespace {

using conformance::new_world;

BodyDef box(double hw, double hh, double mass) {
  BodyDef def;
  def.name = "box";
  def.shape = BoxShape{hw, hh};
  def.mass = mass;
  return def;
}

BodyDef fixed_box(const char* name, double hw, double hh, Pose pose) {
  BodyDef def;
  def.name = name;
  def.type = BodyType::fixed;
  def.shape = BoxShape{hw, hh};
  def.pose = pose;
  return def;
}

double kinetic_energy(const BodyDef& def, const Twist& v) {
  return 0.5 * def.mass * (v.vx * v.vx + v.vy * v.vy) +
         0.5 * box_inertia(def.shape, def.mass) * v.omega * v.omega;
}

}  // namespace

TEST_CASE("free_flight_and_spin_keep_momentum_and_energy_at_every_step_size") {
  // no force, no contact: the velocity must not change and the pose must follow it
  // exactly, whatever dt (semi-implicit Euler is exact here); only rounding may drift
  BodyDef def = box(0.5, 0.25, 2.0);
  def.pose = Pose{0.3, -0.2, 0.1};
  def.velocity = Twist{1.5, -0.7, 2.0};
  const double e0 = kinetic_energy(def, def.velocity);
  const double t_end = 2.0;
  for (const double dt : {0.02, 0.005, 0.00125, 0.0003125}) {
    CAPTURE(dt);
    auto world = new_world();
    const BodyId id = world->add_body(def);
    const int n = static_cast<int>(std::lround(t_end / dt));
    for (int i = 0; i < n; ++i) world->step(dt);
    const double rounding = world->capabilities().double_precision ? 1e-12 : 2e-6;
    const Twist v = world->velocity(id);
    const Pose p = world->pose(id);
    CHECK(std::abs(v.vx - def.velocity.vx) <= rounding * 2.0);
    CHECK(std::abs(v.vy - def.velocity.vy) <= rounding * 2.0);
    CHECK(std::abs(v.omega - def.velocity.omega) <= rounding * 2.0);
    CHECK(std::abs(kinetic_energy(def, v) - e0) <= rounding * 10.0 * e0);
    // float: positions accumulate one rounding of ~1e-7 m per step
    const double drift = world->capabilities().double_precision ? 1e-9 : 1e-7 * n + 1e-6;
    CHECK(std::abs(p.x - (0.3 + 1.5 * t_end)) <= drift);
    CHECK(std::abs(p.y - (-0.2 - 0.7 * t_end)) <= drift);
    CHECK(std::abs(p.theta - (0.1 + 2.0 * t_end)) <= drift);
  }
}

namespace {

struct Slide {
  double deceleration = 0.0;  ///< measured over [0.1, 0.4] s [m/s^2]
  double distance = 0.0;      ///< travelled until the box stopped [m]
};

// A unit box resting on a floor under in-plane gravity g, launched along it at v0.
Slide slide(double dt, double mu, double g, double v0) {
  auto world = new_world();
  world->set_gravity(Vec2{0.0, -g});
  BodyDef floor = fixed_box("floor", 20.0, 0.5, Pose{0.0, -0.5, 0.0});
  floor.friction = mu;
  world->add_body(floor);
  BodyDef b = box(0.5, 0.5, 1.0);
  b.pose = Pose{0.0, 0.5, 0.0};
  b.velocity = Twist{v0, 0.0, 0.0};
  b.friction = mu;
  const BodyId id = world->add_body(b);
  Slide out;
  double v_early = 0.0, v_late = 0.0;
  const double t_stop = v0 / (mu * g);
  const int n = static_cast<int>(std::lround(2.0 * t_stop / dt));
  for (int i = 1; i <= n; ++i) {
    world->step(dt);
    const double t = i * dt;
    if (std::abs(t - 0.1) < 0.5 * dt) v_early = world->velocity(id).vx;
    if (std::abs(t - 0.4) < 0.5 * dt) v_late = world->velocity(id).vx;
  }
  out.deceleration = (v_early - v_late) / 0.3;
  out.distance = world->pose(id).x;
  return out;
}

}  // namespace

TEST_CASE("a_box_sliding_under_friction_decelerates_at_mu_g_and_stops_at_v0_squared_over_2_mu_g") {
  const double mu = 0.5, g = 9.81, v0 = 3.0;
  const double stop = v0 * v0 / (2.0 * mu * g);  // 0.917 m
  std::vector<double> errors;
  for (const double dt : {0.01, 0.0025, 0.000625}) {
    CAPTURE(dt);
    const Slide s = slide(dt, mu, g, v0);
    INFO("deceleration " << s.deceleration << " (mu g = " << mu * g << "), distance " << s.distance
                         << " (" << stop << ")");
    if (new_world()->capabilities().rigid_sliding) {
      CHECK(s.deceleration == doctest::Approx(mu * g).epsilon(0.02));
    } else {
      // the engine declares that sliding contacts separate (MuJoCo: the box hops along in
      // arcs of up to 8 cm, 3.57 m/s^2 on average over [0.1, 0.4] s): only where it stops
      // is comparable
      MESSAGE("sliding contacts separate on this engine: mean deceleration "
              << s.deceleration << " m/s^2 against mu g = " << mu * g);
    }
    errors.push_back(std::abs(s.distance - stop));
    CHECK(errors.back() <= 0.01 * stop + 3.0 * v0 * dt);  // first order in dt
  }
  CHECK(errors.back() <= 0.01 * stop);  // at the finest step within 1%
}

TEST_CASE("a_slow_box_enters_a_slot_the_same_way_at_every_step_size") {
  // a 1 m box pushed down at 2 N into a slot 1.03 m wide: it reaches the floor centred
  // without touching the walls at any dt, and ends at the same place
  const double slot = 1.03, floor_y = -3.0;
  std::vector<Pose> ends;
  const double resting = new_world()->capabilities().position_tolerance;
  for (const double dt : {0.01, 0.0025, 0.000625}) {
    CAPTURE(dt);
    auto world = new_world();
    world->add_body(fixed_box("left", 1.0, 1.5, Pose{-(slot / 2 + 1.0), floor_y + 1.5, 0.0}));
    world->add_body(fixed_box("right", 1.0, 1.5, Pose{slot / 2 + 1.0, floor_y + 1.5, 0.0}));
    world->add_body(fixed_box("floor", 3.0, 0.5, Pose{0.0, floor_y - 0.5, 0.0}));
    BodyDef b = box(0.5, 0.5, 1.0);
    b.pose = Pose{0.0, 1.0, 0.0};
    const BodyId id = world->add_body(b);
    int wall_contacts = 0;
    const int n = static_cast<int>(std::lround(4.0 / dt));
    for (int i = 0; i < n; ++i) {
      world->apply_wrench(id, Wrench{0.0, -2.0, 0.0});
      world->step(dt);
      if (world->pose(id).y > floor_y + 0.6) wall_contacts += world->contact_summary().count;
    }
    CHECK(wall_contacts == 0);
    ends.push_back(world->pose(id));
  }
  for (const Pose& p : ends) {
    CHECK(std::abs(p.x - ends.back().x) < 1e-6);
    CHECK(std::abs(p.y - ends.back().y) <= 2.0 * resting + 1e-6);  // each rests on the floor
    CHECK(std::abs(p.theta) < 1e-6);
  }
}

TEST_CASE("the_peg_jam_converges_under_refinement_at_its_measured_order") {
  // The peg task's PD episode (it jams at the slot mouth: sliding and wedging contacts)
  // on a ladder of physics steps: the outcome is the same at every step and the
  // trajectory converges to within 2 cm of the finest by 128 substeps. Measured observed
  // orders (peglab refine --policy pd --substeps 16,32,64,128,256): Box2D 1.00, Bullet
  // 0.98, MuJoCo 1.00, the engines' first-order integrators (with Bullet's contact
  // breaking threshold at its 0.02 it was 0.47: docs/physics-step.md).
  const PegInsertionTask task{PegInsertionConfig{}};
  const EpisodeRunner run = [&](const std::string&, int substeps, double, int) {
    RolloutRunner runner(new_world(), task, substeps);
    DmpPolicy pd{DmpConfig{}};  // all forcing weights 0: the PD controller
    RandomStream rng(StreamKey{1, 0, 0, 0});
    StudyEpisode e;
    runner.run(pd, rng, e.trajectory);
    e.success = !e.trajectory.diverged && task.success(e.trajectory);
    return e;
  };
  RefinementSettings s;
  s.substeps = {16, 32, 64, 128, 256};
  s.tolerance = 0.02;
  const RefinementStudy st = run_refinement(
      {conformance::g_backend}, s, run, task.episode().control_period, task.episode().clearance);
  const EngineLadder& e = st.engines.front();
  INFO(describe_study(st));
  for (const Rung& r : e.rungs) CHECK(r.outcome == Outcome::failure);
  CHECK(e.verdict == "converged");
  CHECK(e.converged_substeps() <= 128);
  CHECK(e.order >= 0.8);
  CHECK(e.order <= 1.2);
}

}  // namespace peglab
