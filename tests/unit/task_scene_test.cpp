// check_task_scene (core/rollout.hpp): the scene facts every run relies on, refused when a
// RolloutRunner is made, each with a message that names the task's mistake.
#include <doctest/doctest.h>

#include <functional>
#include <memory>
#include <span>
#include <string>

#include "peglab/core/errors.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/core/scene_recorder.hpp"

namespace peglab {
namespace {

BodyDef body(std::string name, double x, double y, BodyType type = BodyType::dynamic) {
  BodyDef d;
  d.name = std::move(name);
  d.shape = {0.1, 0.1};
  d.pose = {x, y, 0.0};
  d.type = type;
  return d;
}

// A task whose scene, episode, tracked bodies and observation are given, to run the check
// directly and through RolloutRunner
class GivenTask final : public Task {
 public:
  using Observe = std::function<State(std::span<const State>)>;
  GivenTask(std::vector<BodyDef> bodies, std::uint32_t controlled, EpisodeSpec ep,
            std::vector<std::string> tracked = {}, Observe observe = {})
      : bodies_(std::move(bodies)),
        controlled_(controlled),
        episode_(ep),
        tracked_(std::move(tracked)),
        observe_(std::move(observe)) {}
  const EpisodeSpec& episode() const override { return episode_; }
  BodyId build(World& world) const override {
    for (const BodyDef& b : bodies_) world.add_body(b);
    return BodyId{controlled_};
  }
  std::vector<std::string> tracked_bodies() const override { return tracked_; }
  State observe(std::span<const State> bodies) const override {
    return observe_ ? observe_(bodies) : bodies[0];
  }
  bool success(const Trajectory&) const override { return false; }
  const std::vector<BodyDef>& bodies() const { return bodies_; }

 private:
  std::vector<BodyDef> bodies_;
  std::uint32_t controlled_;
  EpisodeSpec episode_;
  std::vector<std::string> tracked_;
  Observe observe_;
};

std::string refusal(const GivenTask& task) {
  try {
    check_task_scene(task, task.bodies(), task.build(*std::make_unique<SceneRecorder>()));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string refusal(const std::vector<BodyDef>& bodies, BodyId controlled, const EpisodeSpec& ep) {
  return refusal(GivenTask(bodies, controlled.index, ep));
}

}  // namespace

TEST_CASE("a_sound_scene_passes_and_each_planted_mistake_is_named") {
  EpisodeSpec ep;
  ep.initial_state << 1.0, 2.0, 0.0, 0.0, 0.0, 0.0;
  ep.goal << 3.0, 2.0, 0.0, 0.0, 0.0, 0.0;
  ep.position_bound = 10.0;
  const std::vector<BodyDef> sound = {body("floor", 0.0, -1.0, BodyType::fixed),
                                      body("box", 1.0, 2.0)};
  CHECK(refusal(sound, BodyId{1}, ep).empty());

  CHECK(refusal(sound, BodyId{2}, ep) ==
        "the task's build() returned body #2 as the actuated one but added 2 bodies");
  CHECK(refusal(sound, BodyId{0}, ep).find("actuated body 'floor' is fixed") != std::string::npos);

  std::vector<BodyDef> twins = sound;
  twins[0].name = "box";
  CHECK(refusal(twins, BodyId{1}, ep).find("two bodies called 'box' (#0 and #1)") !=
        std::string::npos);

  EpisodeSpec moved = ep;
  moved.initial_state[1] = 2.5;  // the body says y = 2
  CHECK(refusal(sound, BodyId{1}, moved)
            .find("initial_state (1, 2.5, 0, 0, 0, 0) differs from the observation of its bodies "
                  "as defined (1, 2, 0, 0, 0, 0) (actuated body 'box')") != std::string::npos);
  std::vector<BodyDef> launched = sound;
  launched[1].velocity = Twist{0.0, 0.0, 0.5};  // a start velocity initial_state lacks
  CHECK(refusal(launched, BodyId{1}, ep).find("differs from the observation of its bodies") !=
        std::string::npos);

  EpisodeSpec tight = ep;
  tight.position_bound = 1.5;  // the start (y = 2) is outside
  CHECK(refusal(sound, BodyId{1}, tight)
            .find("the task's start of body 'box' (1, 2, 0, 0, 0, 0) lies outside") !=
        std::string::npos);
  EpisodeSpec far_goal = ep;
  far_goal.goal[0] = 11.0;
  CHECK(refusal(sound, BodyId{1}, far_goal)
            .find("the task's goal (11, 2, 0, 0, 0, 0) lies outside") != std::string::npos);

  std::vector<BodyDef> overlapping = sound;
  overlapping[0].pose = {1.0, 1.9, 0.0};  // the floor through the box
  CHECK(refusal(overlapping, BodyId{1}, ep).find("overlap by") != std::string::npos);
}

TEST_CASE("tracked_bodies_must_name_other_dynamic_bodies_once_and_the_observation_must_match") {
  EpisodeSpec ep;
  ep.initial_state << 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  ep.position_bound = 10.0;
  const std::vector<BodyDef> scene = {body("pusher", 0.0, 0.0), body("box", 1.0, 0.0),
                                      body("wall", 3.0, 0.0, BodyType::fixed)};
  CHECK(refusal(GivenTask(scene, 0, ep, {"box"})).empty());
  CHECK(refusal(GivenTask(scene, 0, ep, {"crate"})) ==
        "the task's tracked_bodies() names 'crate', which build() does not add");
  CHECK(refusal(GivenTask(scene, 0, ep, {"wall"})).find("tracked body 'wall' is fixed") !=
        std::string::npos);
  CHECK(refusal(GivenTask(scene, 0, ep, {"box", "box"})) ==
        "the task's tracked_bodies() names 'box' twice");
  CHECK(refusal(GivenTask(scene, 0, ep, {"pusher"})) ==
        "the task's tracked_bodies() names 'pusher' twice (the actuated body is always "
        "recorded first)");
  // observing the box: initial_state must be the box's defined state, not the pusher's
  const auto box = [](std::span<const State> b) { return b[1]; };
  CHECK(refusal(GivenTask(scene, 0, ep, {"box"}, box))
            .find("differs from the observation of its bodies as defined (1, 0, 0, 0, 0, 0)") !=
        std::string::npos);
  EpisodeSpec at_box = ep;
  at_box.initial_state[0] = 1.0;
  CHECK(refusal(GivenTask(scene, 0, at_box, {"box"}, box)).empty());
  // a tracked body that starts outside the bounds is named
  EpisodeSpec tight = at_box;
  std::vector<BodyDef> far = scene;
  far[1].pose.x = 20.0;
  tight.initial_state[0] = 20.0;
  CHECK(refusal(GivenTask(far, 0, tight, {"box"}, box))
            .find("the task's start of body 'box' (20, 0, 0, 0, 0, 0) lies outside") !=
        std::string::npos);
}

TEST_CASE("rollout_runner_refuses_a_task_with_a_fixed_controlled_body") {
  EpisodeSpec ep;
  const GivenTask task({body("anchor", 0.0, 0.0, BodyType::fixed)}, 0, ep);
  CHECK_THROWS_WITH_AS(RolloutRunner(std::make_unique<SceneRecorder>(), task),
                       doctest::Contains("actuated body 'anchor' is fixed"), InputError);
  const GivenTask sound({body("box", 0.0, 0.0)}, 0, ep);
  CHECK_NOTHROW(RolloutRunner(std::make_unique<SceneRecorder>(), sound));
}

}  // namespace peglab
