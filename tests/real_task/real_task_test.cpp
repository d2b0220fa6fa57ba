// The learners on the real task: the seed's peg insertion on Box2D, with fixed seeds.
//
// Each test runs the loop of `peglab learn` (run_learning, experiments/src/learning.cpp)
// through the C++ API, serially: ask -> one rollout per proposed theta (stream {seed, 0, iteration,
// k}) -> tell -> a noise-free rollout of the new theta (stream {seed, 0, 0, 0}); stop when that
// rollout succeeds. The settings are those of experiments/seed_dmp.toml and
// experiments/seed_linear.toml (whose comments say why each differs from the seed's
// Tables 1-2), so every run here is the run
//
//   peglab learn experiments/seed_<dmp|linear>.toml --learner L --seed S
//
// prints, iteration for iteration; the numbers in the comments were measured with it
// (Debian 12, Box2D 2.4.1, Release). The success region of the DMP problem is a narrow
// valley in (theta_y, theta_theta) (README "Calibration"), so a gradient learner's run is
// sensitive to everything that moves its path; the budgets below leave some room, and the
// comments give the 10-seed statistics the fixed seeds were taken from.
//
// A diverged noise-free rollout stops early, so its cost is a partial sum and looks low:
// every "the cost went down" check below also requires the rollout not to have diverged.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "peglab/backends/builtin.hpp"
#include "peglab/core/random.hpp"
#include "peglab/core/registry.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/learners/finite_differences.hpp"
#include "peglab/learners/pi2.hpp"
#include "peglab/learners/reinforce.hpp"
#include "peglab/learners/samples.hpp"
#include "peglab/policies/dmp.hpp"
#include "peglab/policies/linear_gaussian.hpp"
#include "peglab/tasks/peg_insertion.hpp"

namespace peglab {
namespace {

// experiments/seed_dmp.toml
constexpr int kDmpMaxIterations = 300;
constexpr double kDmpVariance = 0.001;  // [policy] variance (Table 1)
// [learner.reinforce]: batch_size 5, learning_rate 1e-6, baseline 1 (eq. 31);
// [learner.fd]: learning_rate 1e-6, delta 0.01, rollouts_per_estimate 1
// experiments/seed_linear.toml
constexpr int kLinearHorizon = 500;
constexpr double kLinearVariance = 10.0;  // [policy] variance (Table 2)

// One noise-free rollout after an update.
struct Evaluation {
  double cost = 0.0;
  bool success = false;
  bool diverged = false;
};

struct Run {
  int iterations = 0;
  long rollouts = 0;
  bool learned = false;
  Evaluation initial;  // theta_0
  Evaluation last;     // the theta the run ended with
  Eigen::VectorXd theta;
};

// A Box2D world with the peg-insertion task, and one rollout of a policy on it.
class PegWorld {
 public:
  explicit PegWorld(int horizon) {
    register_builtin_backends(backends_);
    PegInsertionConfig config;
    config.horizon = horizon;
    task_ = std::make_unique<PegInsertionTask>(config);
    runner_ = std::make_unique<RolloutRunner>(backends_.at("box2d").create(), *task_);
  }
  const State& goal() const { return task_->episode().goal; }
  const Trajectory& trajectory() const { return trajectory_; }
  void run(Policy& policy, StreamKey key) {
    RandomStream rng(key);
    runner_->run(policy, rng, trajectory_);
  }
  bool success() const {
    return !trajectory_.diverged && task_->success(trajectory_.final_state());
  }

 private:
  Registry<BackendEntry> backends_{"backend"};
  std::unique_ptr<PegInsertionTask> task_;
  std::unique_ptr<RolloutRunner> runner_;
  Trajectory trajectory_;
};

// A rollout of parameters theta: its sample; noise_free runs the policy without exploration.
using RolloutFn =
    std::function<RolloutSample(const Eigen::VectorXd& theta, StreamKey key, bool noise_free)>;

// run_learning's loop (experiments/src/learning.cpp), serial.
Run learn(Learner& learner, PegWorld& world, const RolloutFn& rollout, std::uint64_t seed,
          int max_iterations) {
  Run run;
  auto evaluate = [&] {
    Evaluation e;
    e.cost = rollout(learner.parameters(), StreamKey{seed, 0, 0, 0}, true).cost;
    e.success = world.success();
    e.diverged = world.trajectory().diverged;
    return e;
  };
  run.initial = evaluate();
  run.last = run.initial;
  for (int iteration = 1; iteration <= max_iterations && !run.last.success; ++iteration) {
    const std::vector<Eigen::VectorXd> thetas = learner.ask();
    std::vector<RolloutSample> batch;
    batch.reserve(thetas.size());
    for (std::size_t k = 0; k < thetas.size(); ++k) {
      batch.push_back(
          rollout(thetas[k], StreamKey{seed, 0, static_cast<std::uint64_t>(iteration), k}, false));
    }
    run.rollouts += static_cast<long>(thetas.size());
    learner.tell(batch);
    run.iterations = learner.iteration();
    run.last = evaluate();
  }
  run.learned = run.last.success;
  run.theta = learner.parameters();
  return run;
}

// The seed's 2-parameter DMP problem (section 5.1.1, seed_dmp.toml): theta = (theta_y,
// theta_theta), one basis each (c0 = 0.95, h0 = 2), K = 1, D = 0.5, Q = 100, R = 1,
// horizon 300; PI^2 explores in parameter space (eq. 8, cost eq. 11-12), REINFORCE in
// action space (eq. 13, cost eq. 16-17), FD runs the policy without noise.
struct DmpProblem {
  PegWorld world{300};
  std::vector<Dof> dofs{Dof::y, Dof::theta};
  DmpConfig config;
  DmpCostSpec cost;

  explicit DmpProblem(Exploration exploration) {
    config.stiffness = 1.0;
    config.damping = 0.5;
    config.centres = {0.95};
    config.widths = {2.0};
    config.variance = kDmpVariance;
    config.exploration = exploration;
    cost.learned = dofs;
    cost.state_cost = 100.0;
    cost.control_cost = 1.0;
  }
  Eigen::VectorXd initial() const { return dmp_parameters(DmpPolicy(config), dofs); }
  std::vector<int> groups() const { return dmp_parameter_groups(DmpPolicy(config), dofs); }
  RolloutFn rollout() {
    return [this](const Eigen::VectorXd& theta, StreamKey key, bool noise_free) {
      DmpConfig c = config;
      if (noise_free) c.exploration = Exploration::none;
      DmpPolicy policy(c);
      set_dmp_parameters(policy, dofs, theta);
      world.run(policy, key);
      return dmp_sample(policy, world.trajectory(), world.goal(), cost);
    };
  }
};

// The seed's linear Gaussian policy (section 5.2, seed_linear.toml): Theta (3 x 6) from the
// PD controller [-I | -0.5 I], horizon 500, cost eq. 2-3; FD runs it without noise.
struct LinearProblem {
  PegWorld world{kLinearHorizon};
  LinearGaussianConfig config;

  explicit LinearProblem(double variance) {
    config.stiffness = 1.0;
    config.damping = 0.5;
    config.variance = Eigen::Vector3d::Constant(variance);
  }
  Eigen::VectorXd initial() const { return LinearGaussianPolicy(config).parameters(); }
  RolloutFn rollout() {
    return [this](const Eigen::VectorXd& theta, StreamKey key, bool noise_free) {
      LinearGaussianConfig c = config;
      if (noise_free) c.variance.setZero();
      LinearGaussianPolicy policy(c);
      policy.set_parameters(theta);
      world.run(policy, key);
      return linear_gaussian_sample(policy, world.trajectory(), world.goal());
    };
  }
};

Run learn_dmp_pi2(std::uint64_t seed) {
  DmpProblem problem(Exploration::parameter);
  Pi2Config c;  // [learner.pi2]
  c.batch_size = 5;
  c.h = 10.0;
  c.control_cost = 1.0;
  c.groups = problem.groups();
  Pi2 learner(problem.initial(), c);
  return learn(learner, problem.world, problem.rollout(), seed, kDmpMaxIterations);
}

Run learn_dmp_reinforce(std::uint64_t seed) {
  DmpProblem problem(Exploration::action);
  ReinforceConfig c;  // [learner.reinforce]
  c.batch_size = 5;
  c.learning_rate = 1e-6;
  c.baseline = Baseline::scalar;
  Reinforce learner(problem.initial(), c);
  return learn(learner, problem.world, problem.rollout(), seed, kDmpMaxIterations);
}

Run learn_dmp_fd(std::uint64_t seed, int max_iterations) {
  DmpProblem problem(Exploration::none);
  FiniteDifferencesConfig c;  // [learner.fd]
  c.learning_rate = 1e-6;
  c.delta = 0.01;
  c.rollouts_per_estimate = 1;
  FiniteDifferences learner(problem.initial(), c, learner_stream_key(seed, 0));
  return learn(learner, problem.world, problem.rollout(), seed, max_iterations);
}

}  // namespace

// The start, theta = 0, is the PD controller, which jams (cost 142390, README
// "Calibration"); every run below starts there.

TEST_CASE("real_task_pi2_learns_the_seed_dmp_problem") {
  // Measured, seeds 1-10: learned on 10/10 in 860-1460 rollouts, median 902, quartiles
  // 891-992. Seed 1: 178 iterations, 890 rollouts, cost 142390 -> 47666,
  // theta = (0.129, -0.210).
  const Run run = learn_dmp_pi2(1);
  CHECK(run.learned);
  CHECK(run.rollouts <= 1000);
  CHECK(run.last.cost < 0.5 * run.initial.cost);
  CHECK_FALSE(run.last.diverged);
}

TEST_CASE("real_task_reinforce_learns_the_seed_dmp_problem") {
  // Measured, seeds 1-10: learned on 6/10 (seeds 2, 3, 4, 8, 9, 10) in 30-525 rollouts,
  // median 160; seeds 1-40: 26/40. A failing run is thrown out of the narrow success
  // valley by a batch in which one rollout crossed a cliff of the cost (seed_dmp.toml).
  // Seed 4: 6 iterations, 30 rollouts, cost 142390 -> 64862; seed 8: 10 iterations,
  // 50 rollouts, cost -> 53043.
  for (const std::uint64_t seed : {4u, 8u}) {
    CAPTURE(seed);
    const Run run = learn_dmp_reinforce(seed);
    CHECK(run.learned);
    CHECK(run.rollouts <= 100);
    CHECK(run.last.cost < 0.5 * run.initial.cost);
    CHECK_FALSE(run.last.diverged);
  }
}

TEST_CASE("real_task_fd_lowers_the_cost_of_the_seed_dmp_problem_and_learns") {
  // FD runs the DMP without noise and perturbs along the axes, so its run is the same for
  // every seed. Measured: the noise-free cost falls from 142390 to 142030 in 5 iterations
  // (20 rollouts), and the task is learned after 18 iterations (72 rollouts), cost 48989,
  // theta = (0.145, -0.197).
  const Run early = learn_dmp_fd(1, 5);
  CHECK_FALSE(early.learned);
  CHECK_FALSE(early.last.diverged);
  CHECK(early.last.cost < early.initial.cost);
  const Run run = learn_dmp_fd(1, kDmpMaxIterations);
  CHECK(run.learned);
  CHECK(run.rollouts <= 100);
  CHECK(run.last.cost < 0.5 * run.initial.cost);
  CHECK_FALSE(run.last.diverged);
}

TEST_CASE("real_task_reinforce_lowers_the_cost_of_the_linear_policy_and_learns") {
  LinearProblem problem(kLinearVariance);
  ReinforceConfig c;  // seed_linear.toml [learner.reinforce]
  c.batch_size = 5;
  c.learning_rate = 1e-6;
  c.baseline = Baseline::scalar;
  Reinforce learner(problem.initial(), c);
  // Measured, seeds 1-10: learned on 10/10 in 5-345 rollouts, median 42, quartiles
  // 24-95 (seeds 1-20: 20/20). Seed 1: 4 iterations, 20 rollouts, cost 13853 -> 10271.
  const Run run = learn(learner, problem.world, problem.rollout(), 1, 20);
  CHECK_FALSE(run.last.diverged);
  CHECK(run.last.cost < 0.8 * run.initial.cost);
  CHECK(run.learned);
  CHECK(run.rollouts <= 50);
}

TEST_CASE("real_task_fd_lowers_the_cost_of_the_linear_policy") {
  LinearProblem problem(0.0);  // FD runs the linear policy without noise
  FiniteDifferencesConfig c;   // seed_linear.toml [learner.fd]
  c.learning_rate = 1e-5;
  c.delta = 0.1;
  c.rollouts_per_estimate = 1;
  FiniteDifferences learner(problem.initial(), c, learner_stream_key(1, 0));
  // Measured (the same for every seed): 36 rollouts per iteration (18 parameters); the
  // noise-free cost falls from 13853 to 12023, 11395, 11107, 10987, 10898 in 5
  // iterations (180 rollouts), then stays near 10800 without learning (100 iterations).
  const Run run = learn(learner, problem.world, problem.rollout(), 1, 5);
  CHECK_FALSE(run.last.diverged);
  CHECK_FALSE(run.learned);
  CHECK(run.last.cost < 0.85 * run.initial.cost);
}

}  // namespace peglab
