#include <doctest/doctest.h>

#include <Eigen/LU>
#include <cmath>

#include "peglab/core/errors.hpp"
#include "peglab/learners/finite_differences.hpp"
#include "problems.hpp"

namespace peglab {
namespace {

test::Quadratic quadratic(double noise) {
  test::Quadratic q;
  q.a.resize(2, 2);
  q.a << 2.0, 0.5, 0.5, 1.0;
  q.optimum = Eigen::Vector2d(1.0, -2.0);
  q.noise = noise;
  return q;
}

const Eigen::Vector2d kTheta0(-1.0, 0.0);  // grad J = 2 A (theta - theta*) = (-6, 2)

}  // namespace

TEST_CASE("fd_axis_batch_is_theta_plus_then_minus_each_delta_repeated") {
  FiniteDifferencesConfig c;
  c.delta = 0.5;
  c.rollouts_per_estimate = 2;
  FiniteDifferences fd(Eigen::Vector2d(0.3, 0.4), c);
  const auto batch = fd.ask();
  REQUIRE(batch.size() == 8u);  // 2 perturbations x 2 sides x 2 rollouts
  CHECK(batch[0].isApprox(Eigen::Vector2d(0.8, 0.4)));
  CHECK(batch[1].isApprox(Eigen::Vector2d(0.8, 0.4)));
  CHECK(batch[2].isApprox(Eigen::Vector2d(-0.2, 0.4)));
  CHECK(batch[4].isApprox(Eigen::Vector2d(0.3, 0.9)));
  CHECK(batch[7].isApprox(Eigen::Vector2d(0.3, -0.1)));
  CHECK(fd.ask() == batch);  // asking again gives the same batch
}

TEST_CASE("fd_noise_free_gradient_of_a_quadratic_is_exact_for_axis_and_sphere_perturbations") {
  const test::Quadratic q = quadratic(0.0);
  for (Perturbation kind : {Perturbation::axis, Perturbation::sphere}) {
    FiniteDifferencesConfig c;
    c.delta = 0.7;
    c.perturbation = kind;
    c.perturbation_count = kind == Perturbation::axis ? 0 : 5;
    c.learning_rate = 0.1;
    FiniteDifferences fd(kTheta0, c, StreamKey{9, 0, 0, 1});
    const UpdateInfo info = fd.tell(q.evaluate(fd.ask(), 1, 0));
    const Eigen::VectorXd expected = q.gradient(kTheta0);  // 2 A (theta - theta*)
    CHECK(info.updated);
    CHECK((info.gradient - expected).norm() < 1e-9);
    CHECK((fd.parameters() - (kTheta0 - 0.1 * expected)).norm() < 1e-9);
  }
}

TEST_CASE("fd_eq22_one_parameter_by_hand") {
  // J(0 + 1) = 7, J(0 - 1) = 3: g = (7 - 3) / (2 * 1) = 2; theta <- 0 - 0.25 * 2 = -0.5
  FiniteDifferencesConfig c;
  c.delta = 1.0;
  c.learning_rate = 0.25;
  FiniteDifferences fd(Eigen::VectorXd::Zero(1), c);
  std::vector<RolloutSample> batch(2);
  batch[0].cost = 7.0;
  batch[1].cost = 3.0;
  const UpdateInfo info = fd.tell(batch);
  CHECK(info.gradient[0] == doctest::Approx(2.0));
  CHECK(fd.parameters()[0] == doctest::Approx(-0.5));
  CHECK(info.mean_cost == doctest::Approx(5.0));
  CHECK(fd.iteration() == 1);
}

TEST_CASE("fd_noisy_gradient_is_within_four_standard_errors_axis") {
  // J-hat averages m rollouts of noise sigma: var(DeltaJ_i) = 2 sigma^2 / m and
  // g_i = DeltaJ_i / (2 delta), so SE_i = sqrt(2 sigma^2 / m) / (2 delta).
  const double sigma = 0.5, delta = 0.5;
  const int m = 50;
  const test::Quadratic q = quadratic(sigma);
  FiniteDifferencesConfig c;
  c.delta = delta;
  c.rollouts_per_estimate = m;
  const double se = std::sqrt(2.0 * sigma * sigma / m) / (2.0 * delta);
  const Eigen::VectorXd expected = q.gradient(kTheta0);
  REQUIRE(se < 0.1 * expected.cwiseAbs().minCoeff());  // the test can tell a wrong answer
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    FiniteDifferences fd(kTheta0, c);
    const UpdateInfo info = fd.tell(q.evaluate(fd.ask(), seed, 0));
    CHECK(std::abs(info.gradient[0] - expected[0]) < 4.0 * se);
    CHECK(std::abs(info.gradient[1] - expected[1]) < 4.0 * se);
  }
}

TEST_CASE("fd_noisy_gradient_is_within_four_standard_errors_sphere") {
  // least squares with D = 2 DeltaTheta and independent DeltaJ of variance s2 = 2 sigma^2/m:
  // cov(g) = s2 (D^T D)^-1
  const double sigma = 0.5, delta = 0.5;
  const int m = 20;
  const test::Quadratic q = quadratic(sigma);
  FiniteDifferencesConfig c;
  c.delta = delta;
  c.rollouts_per_estimate = m;
  c.perturbation = Perturbation::sphere;
  c.perturbation_count = 8;
  const Eigen::VectorXd expected = q.gradient(kTheta0);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    FiniteDifferences fd(kTheta0, c, StreamKey{seed, 0, 0, 99});
    const Eigen::MatrixXd d = 2.0 * fd.perturbations();
    const Eigen::MatrixXd cov = (2.0 * sigma * sigma / m) * (d.transpose() * d).inverse();
    const UpdateInfo info = fd.tell(q.evaluate(fd.ask(), seed, 0));
    for (int i = 0; i < 2; ++i) {
      CHECK(std::abs(info.gradient[i] - expected[i]) < 4.0 * std::sqrt(cov(i, i)));
    }
  }
}

TEST_CASE("fd_sphere_perturbations_have_radius_delta_and_depend_only_on_key_and_iteration") {
  FiniteDifferencesConfig c;
  c.delta = 0.3;
  c.perturbation = Perturbation::sphere;
  c.perturbation_count = 6;
  const Eigen::VectorXd theta = Eigen::VectorXd::Zero(3);
  FiniteDifferences a(theta, c, StreamKey{4, 1, 0, 7});
  FiniteDifferences b(theta, c, StreamKey{4, 1, 0, 7});
  FiniteDifferences other(theta, c, StreamKey{5, 1, 0, 7});
  const Eigen::MatrixXd first = a.perturbations();
  CHECK(first.rows() == 6);
  for (int i = 0; i < 6; ++i) CHECK(first.row(i).norm() == doctest::Approx(0.3));
  CHECK(b.perturbations() == first);
  CHECK(other.perturbations() != first);
  // the next iteration draws new ones, the same in both learners
  std::vector<RolloutSample> batch(static_cast<std::size_t>(a.batch_size()));
  a.tell(batch);
  b.tell(batch);
  CHECK(a.perturbations() != first);
  CHECK(a.perturbations() == b.perturbations());
}

TEST_CASE("fd_converges_on_a_noisy_quadratic") {
  const test::Quadratic q = quadratic(0.2);
  FiniteDifferencesConfig c;
  c.delta = 0.2;
  c.rollouts_per_estimate = 16;
  c.learning_rate = 0.2;
  FiniteDifferences fd(kTheta0, c);
  for (std::uint64_t it = 0; it < 100; ++it) fd.tell(q.evaluate(fd.ask(), 3, it));
  // start 2.8 from the optimum; each step contracts the error by 1 - 2 eta lambda(A)
  // (<= 0.69); the noise floor: SE(g) = sqrt(2 0.2^2 / 16) / 0.4 = 0.18, so eta SE = 0.035
  // per step and a stationary spread of about 0.05 per component
  CHECK((fd.parameters() - q.optimum).norm() < 0.2);
}

TEST_CASE("fd_rejects_bad_configs") {
  FiniteDifferencesConfig c;
  c.perturbation_count = 1;  // < l = 2
  CHECK_THROWS_AS(FiniteDifferences(kTheta0, c), InputError);
  FiniteDifferencesConfig d;
  d.delta = 0.0;
  CHECK_THROWS_AS(FiniteDifferences(kTheta0, d), InputError);
  CHECK_THROWS_AS(FiniteDifferences(Eigen::VectorXd(), FiniteDifferencesConfig{}), InputError);
}

TEST_CASE("fd_axis_with_more_rows_than_parameters_repeats_the_axes") {
  FiniteDifferencesConfig c;
  c.delta = 1.0;
  c.perturbation_count = 4;
  FiniteDifferences fd(kTheta0, c);
  const Eigen::MatrixXd& d = fd.perturbations();
  CHECK(d.rows() == 4);
  CHECK(d.row(2) == d.row(0));
  CHECK(d.row(3) == d.row(1));
  // least squares averages the two repeats: DeltaJ_0 = 4, DeltaJ_2 = 6 -> g_0 = 5 / 2
  std::vector<RolloutSample> batch(8);
  const double costs[8] = {4, 0, 1, 1, 6, 0, 1, 1};
  for (int k = 0; k < 8; ++k) batch[static_cast<std::size_t>(k)].cost = costs[k];
  const UpdateInfo info = fd.tell(batch);
  CHECK(info.gradient[0] == doctest::Approx(2.5));
  CHECK(info.gradient[1] == doctest::Approx(0.0));
}

}  // namespace peglab
