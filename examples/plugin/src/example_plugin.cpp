// An example plugin: two tasks, two policies (one learnable), one learner and one suite
// study, registered at run time.
//
//   corner_box     a box on a floor, pushed into the corner a wall makes with it (gravity
//                  in the plane, friction: the contact decides the outcome)
//   pusher_box     a pusher pushes a box to a goal; policies see the box (pusher_box.cpp:
//                  a task with several bodies, its own observation, cost and success)
//   constant_push  a constant wrench, the simplest open-loop policy
//   via_points     a learnable policy: a PD tracking a reference through learned via
//                  points (via_points.cpp)
//   random_search  an elitist (1 + lambda) random search over theta: proposals
//                  theta + sigma N(0, I), keep the best if it beats theta's own cost
//   friction_sweep a suite study: learned policies again with the friction scaled
//                  (friction_sweep.cpp)
#include <algorithm>
#include <cmath>
#include <limits>

#include "friction_sweep.hpp"
#include "peglab/plugin/plugin.hpp"
#include "pusher_box.hpp"
#include "via_points.hpp"

namespace {

using namespace peglab;

class CornerBox final : public Task {
 public:
  CornerBox(double wall_x, double friction) : wall_x_(wall_x), friction_(friction) {
    episode_.gravity = {0.0, -9.81};
    episode_.horizon = 60;  // 6 s at 0.1 s
    // 32 substeps (dt 3.1 ms), from `peglab --plugin libpeglab_example_plugin.so refine
    // --task corner_box --policy constant_push`: Box2D converges (0.01 of its 256-substep
    // run) from 16 substeps, Bullet from 32; MuJoCo stays within 0.017 from 8 substeps on
    // but is not converged: at 64 substeps its box is thrown off (diverged), an open
    // finding (examples/plugin/README.md)
    episode_.substeps = 32;
    episode_.initial_state << 0.0, kHalf, 0.0, 0.0, 0.0, 0.0;
    episode_.goal << wall_x_ - kWallHalf - kHalf, kHalf, 0.0, 0.0, 0.0, 0.0;
    episode_.position_bound = 100.0;
    episode_.angle_bound = 100.0;
    episode_.speed_bound = 100.0;
  }
  const EpisodeSpec& episode() const override { return episode_; }

  BodyId build(World& world) const override {
    BodyDef floor;
    floor.name = "floor";
    floor.type = BodyType::fixed;
    floor.shape = BoxShape{5.0, 0.5};
    floor.pose = Pose{0.0, -0.5, 0.0};  // top face at y = 0
    floor.friction = friction_;
    world.add_body(floor);
    BodyDef wall = floor;
    wall.name = "wall";
    wall.shape = BoxShape{kWallHalf, 1.0};
    wall.pose = Pose{wall_x_, 1.0, 0.0};
    world.add_body(wall);
    BodyDef box;
    box.name = "box";
    box.shape = BoxShape{kHalf, kHalf};
    box.pose = Pose{0.0, kHalf, 0.0};  // resting on the floor
    box.mass = 1.0;
    box.friction = friction_;
    return world.add_body(box);
  }

  // in the corner: within 2 cm of the goal pose, at rest
  bool success(const Trajectory& rollout) const override {
    const State& s = rollout.final_state();
    return pose_distance(s) < 0.02 && std::hypot(s[3], s[4]) < 0.05;
  }

 private:
  static constexpr double kHalf = 0.25;
  static constexpr double kWallHalf = 0.1;
  EpisodeSpec episode_;
  double wall_x_;
  double friction_;
};

class ConstantPush final : public Policy {
 public:
  explicit ConstantPush(Action a) : action_(a) {}
  void begin_episode(const EpisodeSpec&) override {}
  Action act(int, const State&, RandomStream&, double*) override { return action_; }

 private:
  Action action_;
};

class RandomSearch final : public Learner {
 public:
  RandomSearch(const LearnerSetup& setup, int population, double sigma)
      : theta_(setup.initial), key_(setup.key), population_(population), sigma_(sigma) {}

  // theta itself first (its cost is the one to beat), then the proposals
  std::vector<Eigen::VectorXd> ask() override {
    StreamKey key = key_;
    key.iteration += static_cast<std::uint64_t>(iteration_);
    RandomStream rng(key);
    std::vector<Eigen::VectorXd> batch{theta_};
    for (int k = 0; k < population_; ++k) {
      Eigen::VectorXd x = theta_;
      for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += sigma_ * rng.normal();
      batch.push_back(x);
    }
    return batch;
  }

  UpdateInfo tell(const std::vector<RolloutSample>& batch) override {
    const std::vector<Eigen::VectorXd> asked = ask();
    if (batch.size() != asked.size()) throw RunError("random_search: batch of the wrong size");
    UpdateInfo info;
    info.update = Eigen::VectorXd::Zero(theta_.size());
    double sum = 0.0;
    double best = usable(batch[0]) ? batch[0].cost : std::numeric_limits<double>::infinity();
    std::size_t best_k = 0;
    for (std::size_t k = 0; k < batch.size(); ++k) {
      if (!usable(batch[k])) {
        ++info.excluded;
        continue;
      }
      ++info.used;
      sum += batch[k].cost;
      if (batch[k].cost < best) {
        best = batch[k].cost;
        best_k = k;
      }
    }
    if (info.used > 0) info.mean_cost = sum / info.used;
    if (best_k != 0) {
      info.update = asked[best_k] - theta_;
      theta_ = asked[best_k];
      info.updated = true;
    }
    ++iteration_;
    return info;
  }

  const Eigen::VectorXd& parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& theta) override {
    if (theta.size() != theta_.size() || !theta.allFinite()) {
      throw InputError("random_search: set_parameters needs " + std::to_string(theta_.size()) +
                       " finite numbers");
    }
    theta_ = theta;
  }
  int iteration() const override { return iteration_; }
  std::string_view name() const override { return "random_search"; }

 private:
  Eigen::VectorXd theta_;
  StreamKey key_;
  int population_;
  double sigma_;
  int iteration_ = 0;
};

}  // namespace

PEGLAB_PLUGIN(catalog) {
  TaskEntry task;
  task.name = "corner_box";
  task.description = "push a box along a floor into the corner with a wall (example plugin)";
  task.params = {real_param("wall_x", 1.5, 0.6, 4.0, "wall centre x [m]"),
                 real_param("friction", 0.3, 0.0, 2.0, "friction of floor, wall and box")};
  task.make = [](const ParamSet& p) -> std::unique_ptr<Task> {
    return std::make_unique<CornerBox>(p.real("wall_x"), p.real("friction"));
  };
  catalog.tasks.add(std::move(task));
  catalog.tasks.add(peglab_example::pusher_box_task());

  PolicyEntry push;
  push.name = "constant_push";
  push.description = "a constant wrench (fx, fy, torque) (example plugin)";
  push.params = {real_param("fx", 5.0, -100.0, 100.0, "force x [N]"),
                 real_param("fy", 0.0, -100.0, 100.0, "force y [N]"),
                 real_param("torque", 0.0, -100.0, 100.0, "torque [N m]")};
  push.make = [](const ParamSet& p) -> std::unique_ptr<Policy> {
    return std::make_unique<ConstantPush>(Action(p.real("fx"), p.real("fy"), p.real("torque")));
  };
  catalog.policies.add(std::move(push));
  catalog.policies.add(peglab_example::via_points_policy());

  LearnerEntry search;
  search.name = "random_search";
  search.description = "elitist (1 + lambda) random search over theta (example plugin)";
  search.needs = SampleNeeds::cost;
  search.params = {integer_param("population", 4, 1, 1000, "lambda, proposals per iteration"),
                   real_param("sigma", 0.1, 1e-9, 1e3, "proposal standard deviation")};
  search.make = [](const ParamSet& p, const LearnerSetup& setup) -> std::unique_ptr<Learner> {
    return std::make_unique<RandomSearch>(setup, static_cast<int>(p.integer("population")),
                                          p.real("sigma"));
  };
  catalog.learners.add(std::move(search));
  catalog.studies.add(peglab_example::friction_sweep_study());
}
