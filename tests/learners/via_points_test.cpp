// The example plugin's learnable policy (examples/plugin/src/via_points.cpp) against known
// answers, engine-free: its score is the derivative of its Gaussian log-likelihood, its
// theta_0 puts the via points on the line from start to goal, and a wrong theta is refused.
#include <doctest/doctest.h>

#include "../../examples/plugin/src/via_points.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/core/task.hpp"
#include "trajectories.hpp"

namespace peglab {
namespace {

// A task for the policy's cost: the peg-like episode, no scene (never built here)
class EpisodeOnly final : public Task {
 public:
  explicit EpisodeOnly(EpisodeSpec e) : episode_(std::move(e)) {}
  const EpisodeSpec& episode() const override { return episode_; }
  BodyId build(World&) const override { throw RunError("not built in this test"); }
  bool success(const Trajectory&) const override { return false; }

 private:
  EpisodeSpec episode_;
};

struct Fixture {
  PolicyEntry entry = peglab_example::via_points_policy();
  ParamSet policy{"policy 'via_points'", entry.params};
  ParamSet cost{"cost", entry.learnable.cost_params};
  EpisodeOnly task{test::peg_like_episode(50)};

  Fixture() {
    policy.set_texts("dofs", {"y", "theta"});
    policy.set("variance", 0.04);
  }
  std::unique_ptr<LearnablePolicy> learnable(SampleNeeds needs) const {
    return entry.learnable.make(LearnableSetup{policy, cost, needs, task});
  }
};

// sum_t log N(a_t; mu_t(theta), sigma^2 I) on the learned DOFs (y, theta), up to terms free
// of theta, with mu from the noise-free policy at theta on the rollout's own states
double log_likelihood(const LearnablePolicy& l, const Eigen::VectorXd& theta, const Trajectory& tr,
                      const EpisodeSpec& e, double variance) {
  auto mean = l.make(theta, true);
  mean->begin_episode(e);
  RandomStream unused(StreamKey{});
  double sum = 0.0;
  for (int t = 0; t < tr.steps; ++t) {
    const Action mu = mean->act(t, tr.states[static_cast<std::size_t>(t)], unused, nullptr);
    for (const int d : {1, 2}) {
      const double r = tr.actions[static_cast<std::size_t>(t)][d] - mu[d];
      sum -= 0.5 * r * r / variance;
    }
  }
  return sum;
}

}  // namespace

TEST_CASE("via_points_score_is_the_derivative_of_its_log_likelihood") {
  const Fixture f;
  const auto l = f.learnable(SampleNeeds::score);
  Eigen::VectorXd theta = l->initial();
  REQUIRE(theta.size() == 4);  // two via points on y and on theta
  theta += Eigen::Vector4d(0.5, -1.0, 0.2, -0.3);
  auto policy = l->make(theta, false);
  REQUIRE(policy->record_width() == 3);
  const EpisodeSpec& e = f.task.episode();
  const Trajectory tr = test::fake_rollout(*policy, e, StreamKey{3, 0, 0, 0});
  const RolloutSample s = policy->sample(tr, f.task);
  REQUIRE(s.score.size() == 4);
  const Eigen::VectorXd numeric = test::central_differences(
      [&](const Eigen::VectorXd& t) { return log_likelihood(*l, t, tr, e, 0.04); }, theta, 1e-4);
  for (int i = 0; i < 4; ++i) CHECK(s.score[i] == doctest::Approx(numeric[i]).epsilon(1e-6));
  CHECK(s.score.norm() > 1.0);  // not trivially zero
  CHECK(s.cost == doctest::Approx(squared_distance_cost(tr, e.goal)));
}

TEST_CASE("via_points_starts_on_the_line_and_refuses_a_wrong_theta") {
  const Fixture f;
  const auto l = f.learnable(SampleNeeds::cost);
  // knots at 1/3 and 2/3 of the way from s0 = (0, 4, 0) to g = (0, -9, -pi/2)
  const Eigen::VectorXd theta0 = l->initial();
  CHECK(theta0[0] == doctest::Approx(4.0 - 13.0 / 3));
  CHECK(theta0[1] == doctest::Approx(4.0 - 26.0 / 3));
  CHECK(theta0[2] == doctest::Approx(-std::numbers::pi / 6));
  CHECK(l->parameter_names() == std::vector<std::string>{"q1_y", "q2_y", "q1_theta", "q2_theta"});
  // noise-free for a cost learner: no records, no score
  auto p = l->make(theta0, false);
  CHECK(p->record_width() == 0);
  CHECK_THROWS_AS(l->make(Eigen::VectorXd::Zero(3), false), InputError);
  Eigen::VectorXd bad = theta0;
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(l->make(bad, false), InputError);
}

TEST_CASE("via_points_final_cost_adds_the_weighted_final_distance") {
  Fixture f;
  f.cost.set("final_cost", 10.0);
  const auto l = f.learnable(SampleNeeds::cost);
  auto p = l->make(l->initial(), true);
  const EpisodeSpec& e = f.task.episode();
  const Trajectory tr = test::fake_rollout(*p, e, StreamKey{});
  const double expected =
      squared_distance_cost(tr, e.goal) + 10.0 * (tr.final_state() - e.goal).squaredNorm();
  CHECK(p->sample(tr, f.task).cost == doctest::Approx(expected));
}

}  // namespace peglab
