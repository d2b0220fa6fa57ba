// Disturbances (core/disturbance.hpp) on every engine: an impulse changes the actuated
// body's velocity by exactly dv, a force pulse by F tau / m, a triggered one starts after
// the first contact; applied through World only, so every engine must agree.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "conformance.hpp"
#include "peglab/core/rollout.hpp"

namespace peglab {
namespace {

class Still final : public Policy {
 public:
  void begin_episode(const EpisodeSpec&) override {}
  Action act(int, const State&, RandomStream&, double*) override { return Action::Zero(); }
};

// A box of mass 2 at rest, free in the plane; with `wall`, a fixed wall 0.25 m to its right
class FreeBox final : public Task {
 public:
  explicit FreeBox(bool wall) : wall_(wall) {
    episode_.horizon = 10;
    episode_.control_period = 0.1;
    episode_.substeps = 10;
  }
  const EpisodeSpec& episode() const override { return episode_; }
  BodyId build(World& world) const override {
    if (wall_) {
      BodyDef w;
      w.name = "wall";
      w.type = BodyType::fixed;
      w.shape = BoxShape{0.1, 2.0};
      w.pose = Pose{0.85, 0.0, 0.0};  // its face at x = 0.75, the box's at 0.5
      world.add_body(w);
    }
    BodyDef box;
    box.name = "box";
    box.shape = BoxShape{0.5, 0.5};
    box.mass = 2.0;
    box.friction = 0.0;
    return world.add_body(box);
  }
  bool success(const Trajectory&) const override { return false; }

 private:
  bool wall_;
  EpisodeSpec episode_;
};

Trajectory run_with(const Task& task, std::vector<Disturbance> disturbances) {
  RolloutRunner runner(conformance::new_world(), task);
  runner.set_disturbances(std::move(disturbances));
  Still still;
  RandomStream rng(StreamKey{});
  Trajectory tr;
  runner.run(still, rng, tr);
  return tr;
}

}  // namespace

TEST_CASE("an_impulse_changes_the_velocity_by_dv") {
  const FreeBox task(false);
  Disturbance d;
  d.magnitude = 0.5;
  d.direction = std::numbers::pi / 6;
  d.time = 0.2;
  const Trajectory tr = run_with(task, {d});
  // at rest before t = 0.2, then moving at dv (the float engine: 1e-5 relative)
  CHECK(tr.states[2].segment<2>(3).norm() == doctest::Approx(0.0));
  const State& end = tr.final_state();
  CHECK(end[3] == doctest::Approx(0.5 * std::cos(d.direction)).epsilon(1e-5));
  CHECK(end[4] == doctest::Approx(0.5 * std::sin(d.direction)).epsilon(1e-5));
  CHECK(end[5] == doctest::Approx(0.0).epsilon(1e-9));
}

TEST_CASE("a_force_pulse_changes_the_velocity_by_f_tau_over_m") {
  const FreeBox task(false);
  Disturbance d;
  d.kind = DisturbanceKind::force_pulse;
  d.magnitude = 3.0;  // N, on 2 kg for 0.25 s: dv = 0.375 m/s along -y
  d.direction = -std::numbers::pi / 2;
  d.duration = 0.25;
  d.time = 0.1;
  const State end = run_with(task, {d}).final_state();
  CHECK(end[3] == doctest::Approx(0.0).epsilon(1e-9));
  CHECK(end[4] == doctest::Approx(-0.375).epsilon(1e-5));
}

TEST_CASE("execution_noise_changes_the_velocity_by_the_sum_of_its_impulses") {
  // a free 2 kg box: after 10 control steps of 0.1 s, v = sum_t F_t 0.1 s / 2 kg exactly
  const FreeBox task(false);
  DisturbanceSpec spec;
  spec.kind = DisturbanceKind::noise;
  const std::vector<Disturbance> noise = draw_disturbances(spec, 2.0, 5, 10, 0.1);
  double vx = 0.0, vy = 0.0;
  for (const Disturbance& d : noise) {
    vx += d.magnitude * std::cos(d.direction) * 0.1 / 2.0;
    vy += d.magnitude * std::sin(d.direction) * 0.1 / 2.0;
  }
  const State end = run_with(task, noise).final_state();
  CHECK(std::hypot(vx, vy) > 0.1);  // the noise did push
  CHECK(end[3] == doctest::Approx(vx).epsilon(1e-5));
  CHECK(end[4] == doctest::Approx(vy).epsilon(1e-5));
}

TEST_CASE("a_disturbance_at_first_contact_waits_for_the_contact") {
  // pushed right at 1 m/s, the box meets the wall after 0.25 s; then an impulse of 3 m/s
  // to the left, 0.1 s after the contact was seen, sends it back at about 3 m/s
  const FreeBox task(true);
  Disturbance start;
  start.magnitude = 1.0;
  Disturbance rebound;
  rebound.magnitude = 3.0;
  rebound.direction = std::numbers::pi;
  rebound.at_first_contact = true;
  rebound.time = 0.1;
  const Trajectory tr = run_with(task, {start, rebound});
  // (MuJoCo's soft contact lets the box bounce off within one control step, so the
  // control-step contact counts may not show it: the trigger looks at every physics step)
  // the box reaches the wall at t = 0.25: still moving right (or barely back) at 0.3,
  // sent back by the impulse at about 0.35
  CHECK(tr.states[3][3] > -0.5);
  CHECK(tr.states[3][0] == doctest::Approx(0.25).epsilon(0.02));
  CHECK(tr.final_state()[3] < -2.0);
  // without the trigger's contact the box never turns back
  CHECK(run_with(FreeBox(false), {start, rebound}).final_state()[3] > 0.5);
}

}  // namespace peglab
