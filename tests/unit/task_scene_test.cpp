// check_task_scene (core/rollout.hpp): the scene facts every run relies on, refused when a
// RolloutRunner is made, each with a message that names the task's mistake.
#include <doctest/doctest.h>

#include <memory>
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

std::string refusal(const std::vector<BodyDef>& bodies, BodyId controlled, const EpisodeSpec& ep) {
  try {
    check_task_scene(bodies, controlled, ep);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A task whose scene and episode are given, to run the check through RolloutRunner
class GivenTask final : public Task {
 public:
  GivenTask(std::vector<BodyDef> bodies, std::uint32_t controlled, EpisodeSpec ep)
      : bodies_(std::move(bodies)), controlled_(controlled), episode_(ep) {}
  const EpisodeSpec& episode() const override { return episode_; }
  BodyId build(World& world) const override {
    for (const BodyDef& b : bodies_) world.add_body(b);
    return BodyId{controlled_};
  }
  bool success(const State&) const override { return false; }

 private:
  std::vector<BodyDef> bodies_;
  std::uint32_t controlled_;
  EpisodeSpec episode_;
};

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
        "the task's build() returned body #2 as the controlled one but added 2 bodies");
  CHECK(refusal(sound, BodyId{0}, ep).find("controlled body 'floor' is fixed") !=
        std::string::npos);

  std::vector<BodyDef> twins = sound;
  twins[0].name = "box";
  CHECK(refusal(twins, BodyId{1}, ep).find("two bodies called 'box' (#0 and #1)") !=
        std::string::npos);

  EpisodeSpec moved = ep;
  moved.initial_state[1] = 2.5;  // the body says y = 2
  CHECK(refusal(sound, BodyId{1}, moved)
            .find("initial_state (1, 2.5, 0, 0, 0, 0) differs from its controlled body 'box' as "
                  "defined (1, 2, 0, 0, 0, 0)") != std::string::npos);
  std::vector<BodyDef> launched = sound;
  launched[1].velocity = Twist{0.0, 0.0, 0.5};  // a start velocity initial_state lacks
  CHECK(refusal(launched, BodyId{1}, ep).find("differs from its controlled body") !=
        std::string::npos);

  EpisodeSpec tight = ep;
  tight.position_bound = 1.5;  // the start (y = 2) is outside
  CHECK(refusal(sound, BodyId{1}, tight).find("the task's start (1, 2, 0, 0, 0, 0) lies outside") !=
        std::string::npos);
  EpisodeSpec far_goal = ep;
  far_goal.goal[0] = 11.0;
  CHECK(refusal(sound, BodyId{1}, far_goal)
            .find("the task's goal (11, 2, 0, 0, 0, 0) lies outside") != std::string::npos);

  std::vector<BodyDef> overlapping = sound;
  overlapping[0].pose = {1.0, 1.9, 0.0};  // the floor through the box
  CHECK(refusal(overlapping, BodyId{1}, ep).find("overlap by") != std::string::npos);
}

TEST_CASE("rollout_runner_refuses_a_task_with_a_fixed_controlled_body") {
  EpisodeSpec ep;
  const GivenTask task({body("anchor", 0.0, 0.0, BodyType::fixed)}, 0, ep);
  CHECK_THROWS_WITH_AS(RolloutRunner(std::make_unique<SceneRecorder>(), task),
                       doctest::Contains("controlled body 'anchor' is fixed"), InputError);
  const GivenTask sound({body("box", 0.0, 0.0)}, 0, ep);
  CHECK_NOTHROW(RolloutRunner(std::make_unique<SceneRecorder>(), sound));
}

}  // namespace peglab
