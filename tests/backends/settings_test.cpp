// The engine settings the refinement study chose (docs/physics-step.md), one case each:
// each setting reaches its engine and does what its `peglab list --params` line says.
// Engine-specific, so not part of the conformance suite; a case runs only where its
// engine was built.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "peglab/backends/builtin.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/core/registry.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/policies/dmp.hpp"
#include "peglab/tasks/peg_insertion.hpp"

namespace peglab {
namespace {

const Registry<BackendEntry>& backends() {
  static const Registry<BackendEntry> registry = [] {
    Registry<BackendEntry> r{"backend"};
    register_builtin_backends(r);
    return r;
  }();
  return registry;
}

std::unique_ptr<World> world_with(const std::string& backend, const std::string& key,
                                  const std::string& value) {
  ParamSet settings = backends().at(backend).default_settings();
  settings.set_from_string(key, value);
  return backends().at(backend).create(settings);
}

BodyDef box(const char* name, BodyType type, double hw, double hh, Pose pose) {
  BodyDef def;
  def.name = name;
  def.type = type;
  def.shape = BoxShape{hw, hh};
  def.pose = pose;
  return def;
}

[[maybe_unused]] State peg_pd_final_state(std::unique_ptr<World> world, int substeps) {
  const PegInsertionTask task{PegInsertionConfig{}};
  RolloutRunner runner(std::move(world), task, substeps);
  DmpPolicy pd{DmpConfig{}};  // all forcing weights 0: the PD controller, which jams
  RandomStream rng(StreamKey{1, 0, 0, 0});
  Trajectory tr;
  runner.run(pd, rng, tr);
  return tr.final_state();
}

}  // namespace

#if PEGLAB_HAVE_BOX2D
TEST_CASE("box2d_corner_radius_moves_the_contact_points_off_the_corners") {
  // a box resting on a floor: Box2D puts a face contact's points at the ends of the
  // shrunk polygon's face, r inside the true corners (the faces themselves stay put)
  for (const double r : {0.0, 0.01}) {
    CAPTURE(r);
    auto world = world_with("box2d", "corner_radius", std::to_string(r));
    world->set_gravity(Vec2{0.0, -9.81});
    world->add_body(box("floor", BodyType::fixed, 5.0, 0.5, Pose{0.0, -0.5, 0.0}));
    world->add_body(box("resting", BodyType::dynamic, 0.5, 0.5, Pose{0.0, 0.5, 0.0}));
    for (int i = 0; i < 50; ++i) world->step(0.01);
    std::vector<ContactPoint> points;
    world->contacts(points);
    REQUIRE(points.size() == 2);
    for (const ContactPoint& p : points) CHECK(std::abs(p.point.x) == doctest::Approx(0.5 - r));
  }
}

TEST_CASE("box2d_continuous_collision_stops_a_fast_body_that_otherwise_tunnels") {
  // a 0.1 m box at 100 m/s (1 m per 10 ms step) towards a 0.1 m thick wall on
  // [0.92, 1.02]: its fourth step would end at x = 1, past the wall's middle. Started 3 m
  // away, so that Box2D's broadphase has seen the wall ahead before the step that hits it.
  // (Box2D's time of impact targets a separation inside the polygon skin: with sharp
  // polygons it misses the impact, so the setting needs corner_radius > 0, checked below)
  for (const char* ccd : {"false", "true"}) {
    CAPTURE(ccd);
    ParamSet settings = backends().at("box2d").default_settings();
    settings.set("corner_radius", 0.01);
    settings.set_from_string("continuous_collision", ccd);
    auto world = backends().at("box2d").create(settings);
    world->add_body(box("wall", BodyType::fixed, 0.05, 1.0, Pose{0.97, 0.0, 0.0}));
    BodyDef fast = box("fast", BodyType::dynamic, 0.05, 0.05, Pose{-3.0, 0.0, 0.0});
    fast.velocity = Twist{100.0, 0.0, 0.0};
    const BodyId id = world->add_body(fast);
    for (int i = 0; i < 6; ++i) world->step(0.01);
    INFO("x after 6 steps: " << world->pose(id).x);
    if (std::string(ccd) == "true") {
      CHECK(world->pose(id).x < 0.92);  // stopped in front of the wall
    } else {
      CHECK(world->pose(id).x > 1.02);  // through it
    }
  }
  ParamSet sharp = backends().at("box2d").default_settings();
  sharp.set("corner_radius", 0.0);
  sharp.set("continuous_collision", 1.0);
  CHECK_THROWS_WITH_AS(backends().at("box2d").create(sharp),
                       doctest::Contains("continuous_collision needs box2d.corner_radius > 0"),
                       InputError);
}
#endif

#if PEGLAB_HAVE_BULLET
TEST_CASE("bullet_split_impulse_turn_erp_scales_the_rotational_push_out") {
  // a box tilted by 0.1 rad with one corner 1 cm into a floor, at rest, no gravity: one
  // step pushes it out; the rotation of that push-out is scaled by the turn ERP
  auto turn = [](const char* erp) {
    auto world = world_with("bullet", "split_impulse_turn_erp", erp);
    world->add_body(box("floor", BodyType::fixed, 5.0, 0.5, Pose{0.0, -0.5, 0.0}));
    const double tilt = 0.1;
    // the lowest corner of a 1 x 0.5 box turned by tilt sits 0.5 sin + 0.25 cos below centre
    const double drop = 0.5 * std::sin(tilt) + 0.25 * std::cos(tilt);
    const BodyId id =
        world->add_body(box("tilted", BodyType::dynamic, 0.5, 0.25, Pose{0.0, drop - 0.01, tilt}));
    world->step(0.01);
    return world->pose(id).theta - tilt;
  };
  const double whole = turn("1"), tenth = turn("0.1");
  INFO("turn with erp 1: " << whole << " rad, with 0.1: " << tenth << " rad");
  CHECK(std::abs(whole) > 1e-4);
  CHECK(std::abs(whole / tenth) == doctest::Approx(10.0).epsilon(0.2));
}

TEST_CASE("bullet_contact_breaking_threshold_moves_the_wedged_peg") {
  // the PD peg wedges at the slot mouth; Bullet's 0.02 keeps stale points that move where
  // it ends by ~0.1 (docs/physics-step.md); the default 1e-4 ends near Box2D's
  const State fine =
      peg_pd_final_state(world_with("bullet", "contact_breaking_threshold", "1e-4"), 64);
  const State stale =
      peg_pd_final_state(world_with("bullet", "contact_breaking_threshold", "0.02"), 64);
  INFO("final theta with 1e-4: " << fine[2] << ", with 0.02: " << stale[2]);
  CHECK((fine.head<3>() - stale.head<3>()).norm() > 0.05);
}
#endif

#if PEGLAB_HAVE_MUJOCO
TEST_CASE("mujoco_a_fixed_timeconst_keeps_the_contact_as_dt_is_refined") {
  // a 1 kg box pushed by 10 N into a wall rests slightly inside it (soft contact); with a
  // fixed time constant that depth does not change when dt is halved, tied to the step
  // (timeconst 0: 2 dt) it shrinks with the stiffness, ~ 1 / dt^2
  auto depth = [](const char* timeconst, double dt) {
    auto world = world_with("mujoco", "timeconst", timeconst);
    world->add_body(box("wall", BodyType::fixed, 0.5, 2.0, Pose{2.0, 0.0, 0.0}));  // face 1.5
    const BodyId id =
        world->add_body(box("pushed", BodyType::dynamic, 0.5, 0.5, Pose{0.99, 0.0, 0.0}));
    const int n = static_cast<int>(std::lround(0.5 / dt));
    for (int i = 0; i < n; ++i) {
      world->apply_wrench(id, Wrench{10.0, 0.0, 0.0});
      world->step(dt);
    }
    return world->pose(id).x + 0.5 - 1.5;
  };
  const double fixed_coarse = depth("0.01", 0.001), fixed_fine = depth("0.01", 0.0005);
  const double tied_coarse = depth("0", 0.001), tied_fine = depth("0", 0.0005);
  INFO("fixed: " << fixed_coarse << " -> " << fixed_fine << " m; tied: " << tied_coarse << " -> "
                 << tied_fine << " m");
  CHECK(fixed_coarse > 0.0);
  CHECK(fixed_fine == doctest::Approx(fixed_coarse).epsilon(0.05));
  CHECK(tied_coarse / tied_fine == doctest::Approx(4.0).epsilon(0.25));
}
#endif

#if PEGLAB_HAVE_ODE || PEGLAB_HAVE_DART
namespace {

/// A 1 kg unit box hitting a wall head-on at 2 m/s, 1.27 cm away, at dt 0.625 ms (it sinks
/// in by about 1 mm): its velocity after 1 s, when the push-out has ended.
[[maybe_unused]] double rebound_after_impact(std::unique_ptr<World> world) {
  world->add_body(box("wall", BodyType::fixed, 0.5, 2.0, Pose{2.0, 0.0, 0.0}));  // face 1.5
  BodyDef moving = box("moving", BodyType::dynamic, 0.5, 0.5, Pose{0.9873, 0.0, 0.0});
  moving.velocity = Twist{2.0, 0.0, 0.0};
  const BodyId id = world->add_body(moving);
  for (int i = 0; i < 1600; ++i) world->step(0.000625);
  return world->velocity(id).vx;
}

/// A 1 kg box pressed onto a floor (friction 0.5 each) by 10 N and pushed along it by
/// `push` newtons for 0.5 s: how far it moved.
[[maybe_unused]] double slide_under_push(std::unique_ptr<World> world, double push) {
  BodyDef floor = box("floor", BodyType::fixed, 20.0, 0.5, Pose{0.0, -0.5, 0.0});
  floor.friction = 0.5;
  world->add_body(floor);
  BodyDef pressed = box("pressed", BodyType::dynamic, 0.5, 0.5, Pose{0.0, 0.5, 0.0});
  pressed.friction = 0.5;
  const BodyId id = world->add_body(pressed);
  for (int i = 0; i < 50; ++i) {
    world->apply_wrench(id, Wrench{0.0, -10.0, 0.0});
    world->step(0.01);
  }
  const double x0 = world->pose(id).x;
  for (int i = 0; i < 50; ++i) {
    world->apply_wrench(id, Wrench{push, -10.0, 0.0});
    world->step(0.01);
  }
  return world->pose(id).x - x0;
}

/// The PD peg's final state on `threads` threads at once, each with its own world.
[[maybe_unused]] std::vector<State> peg_on_threads(const std::string& backend,
                                                   const std::string& key, const std::string& value,
                                                   int threads) {
  std::vector<State> finals(static_cast<std::size_t>(threads));
  std::vector<std::thread> pool;
  for (int k = 0; k < threads; ++k) {
    pool.emplace_back([&, k] {
      finals[static_cast<std::size_t>(k)] = peg_pd_final_state(world_with(backend, key, value), 32);
    });
  }
  for (std::thread& t : pool) t.join();
  return finals;
}

}  // namespace
#endif

#if PEGLAB_HAVE_ODE
TEST_CASE("ode_max_correcting_vel_caps_the_bounce_of_the_push_out") {
  // ODE pushes an overlap out Baumgarte-style (erp depth / dt, here about 0.34 m/s): the
  // velocity survives as a bounce unless capped
  const double uncapped = rebound_after_impact(world_with("ode", "max_correcting_vel", "1e6"));
  const double capped = rebound_after_impact(world_with("ode", "max_correcting_vel", "0.1"));
  INFO("rebound uncapped " << uncapped << " m/s, capped at 0.1: " << capped << " m/s");
  CHECK(uncapped < -0.3);
  CHECK(capped == doctest::Approx(-0.1).epsilon(1e-6));
}

TEST_CASE("ode_coulomb_friction_makes_the_limit_proportional_to_the_normal_force") {
  // pushed by 0.7 mu N = 3.5 N: Coulomb friction (limit 5 N) holds the box; ODE's own
  // default makes mu = 0.5 a constant limit of 0.5 N, and the box slides
  const double coulomb = slide_under_push(world_with("ode", "coulomb_friction", "true"), 3.5);
  const double constant = slide_under_push(world_with("ode", "coulomb_friction", "false"), 3.5);
  INFO("moved with Coulomb friction " << coulomb << " m, with a constant limit " << constant);
  CHECK(std::abs(coulomb) < 1e-3);
  CHECK(constant > 0.1);
}

TEST_CASE("ode_contacts_per_pair_limits_the_points_of_a_face_contact") {
  // a box resting on a floor: dBoxBox gives 4 points (2 planar points at +z and -z);
  // one point per pair leaves one planar point
  for (const auto& [limit, expected] : {std::pair{"4", 2}, std::pair{"1", 1}}) {
    CAPTURE(limit);
    auto world = world_with("ode", "contacts_per_pair", limit);
    world->set_gravity(Vec2{0.0, -9.81});
    world->add_body(box("floor", BodyType::fixed, 5.0, 0.5, Pose{0.0, -0.5, 0.0}));
    world->add_body(box("resting", BodyType::dynamic, 0.5, 0.5, Pose{0.0, 0.5, 0.0}));
    world->step(0.01);
    CHECK(world->contact_summary().count == expected);
  }
}

TEST_CASE("ode_quickstep_gives_each_world_its_own_random_row_order") {
  // QuickStep reorders its rows with ODE's one process-wide random seed; the adapter swaps
  // in each world's own, so two worlds stepping at once end as one alone does
  const State alone = peg_pd_final_state(world_with("ode", "quickstep", "true"), 32);
  const std::vector<State> together = peg_on_threads("ode", "quickstep", "true", 2);
  for (const State& s : together) CHECK(s == alone);
  // and it is another solver: its jam differs from dWorldStep's in the last digits
  const State dantzig = peg_pd_final_state(world_with("ode", "quickstep", "false"), 32);
  INFO("QuickStep theta " << alone[2] << ", dWorldStep theta " << dantzig[2]);
  CHECK((alone.head<3>() - dantzig.head<3>()).norm() > 1e-4);
}
#endif

#if PEGLAB_HAVE_DART
TEST_CASE("dart_contact_constants_are_process_wide_and_a_conflicting_world_is_refused") {
  {
    auto first = world_with("dart", "erp", "0.2");
    auto same = world_with("dart", "erp", "0.2");  // the same values: fine
    CHECK_THROWS_WITH_AS(world_with("dart", "erp", "0.5"), doctest::Contains("process-wide"),
                         InputError);
  }
  // once no world holds them, other values may be set
  auto other = world_with("dart", "erp", "0.5");
  CHECK(other != nullptr);
}

TEST_CASE("dart_max_error_reduction_velocity_caps_the_bounce_of_the_push_out") {
  const double uncapped =
      rebound_after_impact(world_with("dart", "max_error_reduction_velocity", "1e6"));
  const double capped =
      rebound_after_impact(world_with("dart", "max_error_reduction_velocity", "0.1"));
  INFO("rebound uncapped " << uncapped << " m/s, capped at 0.1: " << capped << " m/s");
  CHECK(uncapped < -0.3);
  CHECK(capped == doctest::Approx(-0.1).epsilon(1e-6));
}

TEST_CASE("dart_collision_detectors_hold_a_resting_box_on_two_points") {
  // DART's own, FCL's primitives, FCL's meshes, ODE's: the box rests on its face
  for (const std::string detector : {"0", "1", "2", "3"}) {
    CAPTURE(detector);
    auto world = world_with("dart", "collision_detector", detector);
    world->set_gravity(Vec2{0.0, -9.81});
    world->add_body(box("floor", BodyType::fixed, 5.0, 0.5, Pose{0.0, -0.5, 0.0}));
    const BodyId id =
        world->add_body(box("resting", BodyType::dynamic, 0.5, 0.5, Pose{0.0, 0.5, 0.0}));
    for (int i = 0; i < 100; ++i) world->step(0.01);
    std::vector<ContactPoint> points;
    world->contacts(points);
    MESSAGE("detector " << detector << ": " << points.size() << " contact points, y "
                        << world->pose(id).y);
    CHECK(points.size() >= 2);
    CHECK(std::abs(world->pose(id).y - 0.5) < 1e-3);
    CHECK(std::abs(world->pose(id).theta) < 1e-6);
  }
}

TEST_CASE("dart_worlds_built_and_run_on_two_threads_at_once_end_as_one_alone") {
  // DART's frame tree has one process-wide root that every world's skeletons join and
  // leave: the adapter serialises building and destroying worlds, so that this is safe
  const State alone = peg_pd_final_state(world_with("dart", "lcp_solver", "0"), 32);
  for (int round = 0; round < 3; ++round) {
    for (const State& s : peg_on_threads("dart", "lcp_solver", "0", 2)) CHECK(s == alone);
  }
}
#endif

}  // namespace peglab
