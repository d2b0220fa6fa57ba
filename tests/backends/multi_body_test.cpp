// Tasks with more than one moving body, on every engine: the rollout records each tracked
// body, the policy sees the task's observation, the divergence guard watches every
// recorded body, and a fixed body at an angle is honoured by the contact it makes.
#include <doctest/doctest.h>

#include <cmath>

#include "conformance.hpp"
#include "peglab/core/rollout.hpp"

namespace peglab {
namespace {

// Pushes with a constant force along x and remembers what it was shown at step 1
class Shove final : public Policy {
 public:
  explicit Shove(double force) : force_(force) {}
  void begin_episode(const EpisodeSpec&) override {}
  Action act(int step, const State& s, RandomStream&, double*) override {
    if (step == 1) seen = s;
    return Action(force_, 0.0, 0.0);
  }
  State seen = State::Zero();

 private:
  double force_;
};

// Free plane, no friction, no gravity: a pusher (1 kg) 0.1 m behind a box (3 kg). The
// policy sees the box (observe_box) or, by default, the pusher; box_speed > 0 launches the
// box at the start (for the guard).
class PushPair final : public Task {
 public:
  PushPair(bool observe_box, double box_speed, double position_bound)
      : observe_box_(observe_box), box_speed_(box_speed) {
    episode_.horizon = 10;
    episode_.substeps = 20;
    episode_.position_bound = position_bound;
    if (observe_box) episode_.initial_state << 0.6, 0.0, 0.0, box_speed, 0.0, 0.0;
  }
  const EpisodeSpec& episode() const override { return episode_; }
  BodyId build(World& world) const override {
    BodyDef pusher;
    pusher.name = "pusher";
    pusher.shape = BoxShape{0.1, 0.1};
    pusher.mass = 1.0;
    pusher.friction = 0.0;
    BodyDef box = pusher;
    box.name = "box";
    box.shape = BoxShape{0.4, 0.4};
    box.mass = 3.0;
    box.pose = Pose{0.6, 0.0, 0.0};  // its left face at 0.2, the pusher's right at 0.1
    box.velocity = Twist{box_speed_, 0.0, 0.0};
    world.add_body(box);
    return world.add_body(pusher);
  }
  std::vector<std::string> tracked_bodies() const override { return {"box"}; }
  State observe(std::span<const State> bodies) const override {
    return observe_box_ ? bodies[1] : bodies[0];
  }
  bool success(const Trajectory& rollout) const override {
    return rollout.body(rollout.steps, 1)[0] > 1.0;
  }

 private:
  bool observe_box_;
  double box_speed_;
  EpisodeSpec episode_;
};

}  // namespace

TEST_CASE("a_tracked_body_is_recorded_and_observed_and_the_pair_keeps_the_pushs_momentum") {
  const PushPair task(true, 0.0, 100.0);
  RolloutRunner runner(conformance::new_world(), task);
  REQUIRE(runner.recorded_bodies().size() == 2);
  CHECK(runner.recorded_bodies()[0] == runner.controlled_body());
  Shove shove(4.0);
  RandomStream rng(StreamKey{});
  Trajectory tr;
  runner.run(shove, rng, tr);
  REQUIRE_FALSE(tr.diverged);
  REQUIRE(tr.body_count == 2);
  for (int t = 0; t <= tr.steps; ++t) {
    CHECK(tr.states[static_cast<std::size_t>(t)] == tr.body(t, 1));  // observe(): the box
  }
  CHECK(shove.seen == tr.body(1, 1));  // the policy was shown the box, not the pusher
  CHECK(tr.body(0, 0)[0] == 0.0);
  CHECK(tr.body(0, 1)[0] == doctest::Approx(0.6).epsilon(1e-6));
  // 4 N for 1 s on 1 kg reaches the box (0.1 m gap) early; from then on the pair shares
  // the push's momentum 4 N s between 1 kg and 3 kg: contacts are internal forces
  const State& pusher = tr.body(tr.steps, 0);
  const State& box = tr.body(tr.steps, 1);
  CHECK(box[3] > 0.5);  // the box was pushed
  CHECK(1.0 * pusher[3] + 3.0 * box[3] == doctest::Approx(4.0).epsilon(0.01));
  CHECK(pusher[0] < box[0] - 0.4);  // behind it, not through it
}

TEST_CASE("the_divergence_guard_watches_every_recorded_body") {
  // the box leaves |x| <= 2.1 m (0.6 + 2 m/s x t) while the pusher, observed, stays inside
  const PushPair task(false, 2.0, 2.1);
  RolloutRunner runner(conformance::new_world(), task);
  Shove idle(0.0);
  RandomStream rng(StreamKey{});
  Trajectory tr;
  runner.run(idle, rng, tr);
  CHECK(tr.diverged);
  CHECK(tr.diverged_at == 7);  // x = 0.6 + 2 (t + 1) 0.1 first exceeds 2.1 at t = 7 (2.2 m)
  CHECK(std::abs(tr.body(tr.steps, 0)[0]) < 2.0);
}

// A block resting on a fixed plank tilted by alpha, under gravity with friction mu: it
// stays put when mu > tan(alpha) and slides down the slope, along it, when mu < tan(alpha)
TEST_CASE("a_fixed_body_at_an_angle_supports_and_guides_a_resting_block") {
  const double alpha = 0.3;
  for (const double mu : {0.6, 0.05}) {
    CAPTURE(mu);
    auto world = conformance::new_world();
    world->set_gravity(Vec2{0.0, -9.81});
    BodyDef plank;
    plank.name = "plank";
    plank.type = BodyType::fixed;
    plank.shape = BoxShape{3.0, 0.1};
    plank.pose = Pose{0.0, 0.0, alpha};
    plank.friction = mu;
    world->add_body(plank);
    BodyDef block;
    block.name = "block";
    block.shape = BoxShape{0.2, 0.2};
    block.friction = mu;
    // centred on the plank's top face, rotated with it: (0, 0.1 + 0.2) in plank axes
    block.pose = Pose{-0.3 * std::sin(alpha), 0.3 * std::cos(alpha), alpha};
    const BodyId id = world->add_body(block);
    const double dt = 0.001;
    for (int k = 0; k < 500; ++k) world->step(dt);  // 0.5 s
    const Pose p = world->pose(id);
    const double dx = p.x - block.pose.x, dy = p.y - block.pose.y;
    const double moved = std::hypot(dx, dy);
    if (mu > std::tan(alpha)) {
      CHECK(moved < 0.01);
      CHECK(std::abs(p.theta - alpha) < 0.01);
    } else {
      // down the slope: direction (-cos alpha, -sin alpha); s = g (sin a - mu cos a) t^2 / 2
      const double expected = 0.5 * 9.81 * (std::sin(alpha) - mu * std::cos(alpha)) * 0.25;
      CHECK(moved == doctest::Approx(expected).epsilon(0.05));
      CHECK(std::atan2(-dy, -dx) == doctest::Approx(alpha).epsilon(0.02));
      CHECK(std::abs(p.theta - alpha) < 0.02);
    }
  }
}

}  // namespace peglab
