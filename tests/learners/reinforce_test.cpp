#include <doctest/doctest.h>

#include <cmath>

#include "peglab/learners/reinforce.hpp"
#include "problems.hpp"
#include "trajectories.hpp"

namespace peglab {
namespace {

const Eigen::Vector2d kTheta(-0.5, 0.2);

std::vector<const RolloutSample*> pointers(const std::vector<RolloutSample>& batch) {
  std::vector<const RolloutSample*> out;
  for (const RolloutSample& s : batch) out.push_back(&s);
  return out;
}

}  // namespace

TEST_CASE("reinforce_eq32_by_hand_with_each_baseline") {
  // two samples: C = 1, score (1, 0); C = 3, score (1, 2)
  std::vector<RolloutSample> batch(2);
  batch[0].cost = 1.0;
  batch[0].score = Eigen::Vector2d(1.0, 0.0);
  batch[1].cost = 3.0;
  batch[1].score = Eigen::Vector2d(1.0, 2.0);
  const auto s = pointers(batch);
  // none: g = ((1)(1,0) + (3)(1,2)) / 2 = (2, 3)
  CHECK(Reinforce::estimate_gradient(s, Baseline::none).isApprox(Eigen::Vector2d(2.0, 3.0)));
  // scalar eq. 31: ||score||^2 = 1, 5 -> b = (1*1 + 3*5) / 6 = 8/3
  // g = ((1 - 8/3)(1,0) + (3 - 8/3)(1,2)) / 2 = ((-5/3 + 1/3), 2/3) / 2 = (-2/3, 1/3)
  CHECK(Reinforce::baseline(s, Baseline::scalar)[0] == doctest::Approx(8.0 / 3.0));
  CHECK(Reinforce::estimate_gradient(s, Baseline::scalar)
            .isApprox(Eigen::Vector2d(-2.0 / 3.0, 1.0 / 3.0)));
  // per component: b_0 = (1 + 3) / 2 = 2, b_1 = (3 * 4) / 4 = 3
  // g_0 = ((1 - 2) + (3 - 2)) / 2 = 0, g_1 = (0 + (3 - 3) 2) / 2 = 0
  const Eigen::VectorXd b = Reinforce::baseline(s, Baseline::per_component);
  CHECK(b[0] == doctest::Approx(2.0));
  CHECK(b[1] == doctest::Approx(3.0));
  CHECK(Reinforce::estimate_gradient(s, Baseline::per_component).norm() < 1e-15);
  // the learner: theta <- theta - eta g
  ReinforceConfig c;
  c.batch_size = 2;
  c.learning_rate = 0.5;
  c.baseline = Baseline::none;
  Reinforce learner(Eigen::Vector2d(1.0, 1.0), c);
  CHECK(learner.ask().size() == 2u);
  const UpdateInfo info = learner.tell(batch);
  CHECK(info.updated);
  CHECK(learner.parameters().isApprox(Eigen::Vector2d(0.0, -0.5)));
  CHECK(info.mean_cost == doctest::Approx(2.0));
}

TEST_CASE("reinforce_baselines_weight_by_the_squared_score") {
  // three samples whose scores differ in size, so that weighting by score^2 (eq. 31 and
  // the per-component optimum) and by |score| give different baselines:
  // C = 1, score (1, 0); C = 3, score (1, 2); C = 5, score (2, 1)
  std::vector<RolloutSample> batch(3);
  const double costs[3] = {1.0, 3.0, 5.0};
  const Eigen::Vector2d scores[3] = {{1.0, 0.0}, {1.0, 2.0}, {2.0, 1.0}};
  for (int k = 0; k < 3; ++k) {
    batch[static_cast<std::size_t>(k)].cost = costs[k];
    batch[static_cast<std::size_t>(k)].score = scores[k];
  }
  const auto s = pointers(batch);
  // per component: b_0 = (1*1 + 3*1 + 5*4) / (1 + 1 + 4) = 4 (|score|: 14/4 = 3.5),
  // b_1 = (0 + 3*4 + 5*1) / (0 + 4 + 1) = 3.4 (|score|: 11/3)
  const Eigen::VectorXd b = Reinforce::baseline(s, Baseline::per_component);
  CHECK(b[0] == doctest::Approx(4.0).epsilon(1e-14));
  CHECK(b[1] == doctest::Approx(3.4).epsilon(1e-14));
  // g_h = mean_k (C_k - b_h) score_kh = ((-3 - 1 + 2) / 3, (0 - 0.8 + 1.6) / 3)
  CHECK((Reinforce::estimate_gradient(s, Baseline::per_component) -
         Eigen::Vector2d(-2.0 / 3.0, 0.8 / 3.0))
            .norm() < 1e-14);
  // scalar: ||score||^2 = 1, 5, 5 -> b = (1 + 15 + 25) / 11 = 41/11 (|score|-weighted:
  // (1 + 3 sqrt5 + 5 sqrt5) / (1 + 2 sqrt5))
  CHECK(Reinforce::baseline(s, Baseline::scalar)[0] == doctest::Approx(41.0 / 11.0).epsilon(1e-14));
}

TEST_CASE("reinforce_zero_score_denominators_give_a_zero_baseline") {
  std::vector<RolloutSample> batch(2);
  batch[0].cost = 4.0;
  batch[0].score = Eigen::Vector2d(0.0, 1.0);
  batch[1].cost = 2.0;
  batch[1].score = Eigen::Vector2d(0.0, 0.0);
  const auto s = pointers(batch);
  const Eigen::VectorXd b = Reinforce::baseline(s, Baseline::per_component);
  CHECK(b[0] == 0.0);  // no score on component 0 anywhere
  CHECK(b[1] == doctest::Approx(4.0));
  batch[0].score.setZero();
  CHECK(Reinforce::baseline(s, Baseline::scalar).isZero());
  CHECK(Reinforce::estimate_gradient(s, Baseline::scalar).allFinite());
}

TEST_CASE("linear_system_analytic_gradient_matches_central_differences_of_its_j") {
  const test::LinearSystem sys;
  const Eigen::Vector2d g = sys.gradient(kTheta);
  const Eigen::VectorXd numeric = test::central_differences(
      [&](const Eigen::VectorXd& t) { return sys.value(Eigen::Vector2d(t)); },
      Eigen::VectorXd(kTheta), 1e-6);
  for (int i = 0; i < 2; ++i) CHECK(g[i] == doctest::Approx(numeric[i]).epsilon(1e-6));
}

TEST_CASE("reinforce_gradient_matches_the_analytic_gradient_of_a_linear_gaussian_system") {
  // x_{t+1} = x_t + theta_0 x_t + theta_1 + eps_t: J and grad J analytic (problems.hpp).
  // The tolerance: 4 standard errors of the mean of the per-rollout terms, estimated from
  // the same rollouts (the batch-estimated baselines add an O(1/K) bias, far below it).
  const test::LinearSystem sys;
  const Eigen::Vector2d expected = sys.gradient(kTheta);
  const int k = 20000;
  for (Baseline kind : {Baseline::none, Baseline::scalar, Baseline::per_component}) {
    ReinforceConfig c;
    c.batch_size = k;
    c.learning_rate = 0.0;
    c.baseline = kind;
    Reinforce learner(kTheta, c);
    const std::vector<RolloutSample> batch = sys.batch(learner.ask(), 11, 0);
    const UpdateInfo info = learner.tell(batch);
    const Eigen::VectorXd b = Reinforce::baseline(pointers(batch), kind);
    for (int h = 0; h < 2; ++h) {
      double sum = 0.0, sum2 = 0.0;
      for (const RolloutSample& s : batch) {
        const double term = (s.cost - b[h]) * s.score[h];
        sum += term;
        sum2 += term * term;
      }
      const double mean = sum / k;
      const double se = std::sqrt((sum2 / k - mean * mean) / (k - 1));
      REQUIRE(se < 0.1 * std::abs(expected[h]));  // precise enough to catch a wrong formula
      CHECK(std::abs(info.gradient[h] - expected[h]) < 4.0 * se);
    }
  }
}

TEST_CASE("reinforce_baselines_reduce_the_variance_of_the_estimate") {
  // the same 400 batches of K = 10 rollouts under each baseline; far from the goal
  // (x_0 = 3) the cost has a large common part that a baseline removes
  test::LinearSystem sys;
  sys.x0 = 3.0;
  const Eigen::Vector2d expected = sys.gradient(kTheta);
  const int batches = 400, k = 10;
  double err[3] = {0.0, 0.0, 0.0};
  const Baseline kinds[3] = {Baseline::none, Baseline::scalar, Baseline::per_component};
  for (int it = 0; it < batches; ++it) {
    const std::vector<RolloutSample> batch =
        sys.batch(std::vector<Eigen::VectorXd>(k, kTheta), 21, static_cast<std::uint64_t>(it));
    for (int i = 0; i < 3; ++i) {
      err[i] += (Reinforce::estimate_gradient(pointers(batch), kinds[i]) - expected).squaredNorm() /
                batches;
    }
  }
  // mean squared error around the true gradient (variance, plus the small baseline bias)
  CHECK(err[1] < 0.5 * err[0]);
  CHECK(err[2] < 0.5 * err[0]);
}

TEST_CASE("reinforce_descends_on_the_linear_system") {
  const test::LinearSystem sys;
  ReinforceConfig c;
  c.batch_size = 50;
  c.learning_rate = 0.02;
  Reinforce learner(kTheta, c);
  const double j0 = sys.value(kTheta);
  for (std::uint64_t it = 0; it < 100; ++it) learner.tell(sys.batch(learner.ask(), 5, it));
  // the optimum is theta = (-1, 0) (x_1 = eps), J* = T sigma^2 = 0.45; J(theta_0) = 1.945
  CHECK(sys.value(learner.parameters()) < 0.5 * j0);
}

}  // namespace peglab
