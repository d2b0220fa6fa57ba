#include <doctest/doctest.h>

#include <cmath>

#include "peglab/core/errors.hpp"
#include "peglab/policies/dmp.hpp"
#include "peglab/policies/linear_gaussian.hpp"
#include "peglab/policies/samples.hpp"
#include "trajectories.hpp"

namespace peglab {

TEST_CASE("linear_gaussian_starts_at_the_pd_controller") {
  LinearGaussianConfig c;
  c.variance.setZero();
  LinearGaussianPolicy lg(c);
  PdPolicy pd(1.0, 0.5);
  const EpisodeSpec e = test::peg_like_episode(10);
  lg.begin_episode(e);
  pd.begin_episode(e);
  State s;
  s << 0.3, 2.0, -0.4, 0.1, -1.0, 0.2;
  RandomStream rng(StreamKey{});
  const Action a = lg.act(0, s, rng, nullptr);
  const Action b = pd.act(0, s, rng, nullptr);
  CHECK((a - b).norm() < 1e-15);
  CHECK(lg.gains()(1, 1) == -1.0);
  CHECK(lg.gains()(2, 5) == -0.5);
  CHECK(lg.gains()(0, 1) == 0.0);
}

TEST_CASE("linear_gaussian_act_adds_recorded_noise_and_records_the_feature") {
  LinearGaussianConfig c;
  c.variance = Eigen::Vector3d(4.0, 1.0, 0.25);
  LinearGaussianPolicy lg(c);
  const EpisodeSpec e = test::peg_like_episode(10);
  lg.begin_episode(e);
  State s;
  s << 0.3, 2.0, -0.4, 0.1, -1.0, 0.2;
  RandomStream rng(StreamKey{5, 0, 0, 0});
  double record[9];
  const Action a = lg.act(0, s, rng, record);
  RandomStream again(StreamKey{5, 0, 0, 0});
  CHECK(record[0] == doctest::Approx(2.0 * again.normal()));
  CHECK(record[1] == doctest::Approx(1.0 * again.normal()));
  CHECK(record[2] == doctest::Approx(0.5 * again.normal()));
  const State f = s - e.goal;
  for (int i = 0; i < 6; ++i) CHECK(record[3 + i] == f[i]);
  const Action mean = lg.gains() * f;
  for (int d = 0; d < 3; ++d) CHECK(a[d] == doctest::Approx(mean[d] + record[d]));
}

TEST_CASE("linear_gaussian_parameters_are_theta_row_major") {
  LinearGaussianPolicy lg{LinearGaussianConfig{}};
  Eigen::VectorXd theta(18);
  for (int i = 0; i < 18; ++i) theta[i] = i;
  lg.set_parameters(theta);
  CHECK(lg.gains()(1, 4) == 10.0);  // 6 * 1 + 4
  CHECK(lg.gains()(2, 0) == 12.0);
  CHECK(lg.parameters() == theta);
  CHECK_THROWS_AS(lg.set_parameters(Eigen::VectorXd::Zero(17)), InputError);
}

TEST_CASE("linear_gaussian_score_is_the_gradient_of_the_log_likelihood") {
  // sum_t Sigma^-1 eps_t (s_t - g)^T against central differences of sum_t log pi(a_t|s_t)
  LinearGaussianConfig c;
  c.variance = Eigen::Vector3d(2.0, 0.5, 0.1);
  LinearGaussianPolicy lg(c);
  const EpisodeSpec e = test::peg_like_episode(25);
  const Trajectory tr = test::fake_rollout(lg, e, StreamKey{6, 0, 0, 0});
  const Eigen::VectorXd score = lg.score(tr.records.data(), tr.steps);
  REQUIRE(score.size() == 18);
  const Eigen::VectorXd theta = lg.parameters();
  LinearGaussianPolicy probe(c);
  probe.begin_episode(e);
  auto log_likelihood = [&](const Eigen::VectorXd& th) {
    probe.set_parameters(th);
    double sum = 0.0;
    for (int t = 0; t < tr.steps; ++t) {
      sum += probe.log_density(tr.actions[static_cast<std::size_t>(t)],
                               tr.states[static_cast<std::size_t>(t)]);
    }
    return sum;
  };
  const Eigen::VectorXd numeric = test::central_differences(log_likelihood, theta, 1e-5);
  for (int i = 0; i < 18; ++i) CHECK(score[i] == doctest::Approx(numeric[i]).epsilon(1e-5));
  // and the sample: eq. 2-3 cost, the same score
  const RolloutSample s = linear_gaussian_sample(lg, tr, e.goal);
  CHECK(s.cost == squared_distance_cost(tr, e.goal));
  CHECK(s.score == score);
}

TEST_CASE("linear_gaussian_score_needs_a_positive_variance") {
  LinearGaussianConfig c;
  c.variance = Eigen::Vector3d(1.0, 0.0, 1.0);
  LinearGaussianPolicy lg(c);
  double record[9] = {};
  CHECK_THROWS_AS(lg.score(record, 1), InputError);
  LinearGaussianConfig bad;
  bad.variance = Eigen::Vector3d(1.0, -1.0, 1.0);
  CHECK_THROWS_AS(LinearGaussianPolicy{bad}, InputError);
}

TEST_CASE("linear_gaussian_policy_entry_makes_the_policy_from_params") {
  const PolicyEntry entry = linear_gaussian_policy_entry();
  CHECK(entry.name == "linear_gaussian");
  ParamSet p = entry.default_params();
  p.set("variance", 3.0);
  const std::unique_ptr<Policy> policy = entry.make(p);
  REQUIRE(policy != nullptr);
  CHECK(policy->record_width() == 9);
  CHECK(policy->record_fields().size() == 9u);
}

}  // namespace peglab
