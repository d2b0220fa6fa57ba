// A benign second plugin, and a task with planted mistakes.
// - the policy "idle": a run can differ from another only in the set of plugins it loaded
//   (tests/cli/plugin_test.sh: resume refuses such a change);
// - the task "flawed_box" (parameter mistake): 0 a sound box to push; 1 its controlled body
//   fixed; 2 initial_state unlike the body's pose; 3 two bodies of one name; 4 a goal
//   outside the divergence bounds; 5 a tracked body it does not add; 6 a declared state
//   cost that turns negative at the last step; 7 a dynamic body it neither actuates nor
//   tracks. check-task and RolloutRunner must refuse 1-5, check-task and every cost 6;
//   check-task warns of 7;
// - the policy "restless": pushes harder in every episode it runs (a hidden counter), so
//   check-task's reruns must differ.
#include "peglab/plugin/plugin.hpp"

namespace {

class Idle final : public peglab::Policy {
 public:
  void begin_episode(const peglab::EpisodeSpec&) override {}
  peglab::Action act(int, const peglab::State&, peglab::RandomStream&, double*) override {
    return peglab::Action::Zero();
  }
};

class Restless final : public peglab::Policy {
 public:
  void begin_episode(const peglab::EpisodeSpec&) override { ++episodes_; }
  peglab::Action act(int, const peglab::State&, peglab::RandomStream&, double*) override {
    return peglab::Action(0.1 * episodes_, 0.0, 0.0);
  }

 private:
  static inline int episodes_ = 0;
};

class FlawedBox final : public peglab::Task {
 public:
  explicit FlawedBox(int mistake) : mistake_(mistake) {
    episode_.goal << 1.0, 0.0, 0.0, 0.0, 0.0, 0.0;
    episode_.horizon = 50;
    episode_.position_bound = 10.0;
    if (mistake_ == 2) episode_.initial_state[0] = 0.5;
    if (mistake_ == 4) episode_.position_bound = 0.5;  // the goal x = 1 is outside
  }
  const peglab::EpisodeSpec& episode() const override { return episode_; }
  peglab::BodyId build(peglab::World& world) const override {
    peglab::BodyDef box;
    box.name = "box";
    box.shape = peglab::BoxShape{0.1, 0.1};
    if (mistake_ == 1) box.type = peglab::BodyType::fixed;
    if (mistake_ == 3) {
      peglab::BodyDef other = box;
      other.pose = peglab::Pose{0.0, 1.0, 0.0};
      world.add_body(other);
    }
    if (mistake_ == 7) {  // a dynamic body the task neither actuates nor tracks
      peglab::BodyDef loose = box;
      loose.name = "loose";
      loose.pose = peglab::Pose{0.0, 1.0, 0.0};
      world.add_body(loose);
    }
    return world.add_body(box);
  }
  bool success(const peglab::Trajectory& rollout) const override {
    return pose_distance(rollout.final_state()) < 0.05;
  }
  std::vector<std::string> tracked_bodies() const override {
    if (mistake_ == 5) return {"crate"};
    return {};
  }
  std::optional<double> state_cost(const peglab::Trajectory& rollout, int t) const override {
    if (mistake_ != 6) return std::nullopt;
    return t == rollout.steps ? -1.0 : pose_distance(rollout.states[static_cast<std::size_t>(t)]);
  }

 private:
  peglab::EpisodeSpec episode_;
  int mistake_;
};

}  // namespace

PEGLAB_PLUGIN(catalog) {
  peglab::PolicyEntry idle;
  idle.name = "idle";
  idle.description = "no action at all (test plugin)";
  idle.make = [](const peglab::ParamSet&) -> std::unique_ptr<peglab::Policy> {
    return std::make_unique<Idle>();
  };
  catalog.policies.add(std::move(idle));

  peglab::PolicyEntry restless;
  restless.name = "restless";
  restless.description = "pushes harder in every episode (test plugin: not reproducible)";
  restless.make = [](const peglab::ParamSet&) -> std::unique_ptr<peglab::Policy> {
    return std::make_unique<Restless>();
  };
  catalog.policies.add(std::move(restless));

  peglab::TaskEntry flawed;
  flawed.name = "flawed_box";
  flawed.description = "a box with a planted mistake (test plugin)";
  flawed.params = {peglab::integer_param("mistake", 0, 0, 7, "which mistake (0: none)")};
  flawed.make = [](const peglab::ParamSet& p) -> std::unique_ptr<peglab::Task> {
    return std::make_unique<FlawedBox>(static_cast<int>(p.integer("mistake")));
  };
  catalog.tasks.add(std::move(flawed));
}
