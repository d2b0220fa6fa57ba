// CMA-ES (learners/cmaes.hpp): the strategy parameters of Hansen's Table 1 worked out here
// from the tutorial's formulas, determinism, divergence handling and convergence. Its
// behaviour against an independent implementation is compare_cmaes.py.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "peglab/core/errors.hpp"
#include "peglab/learners/cmaes.hpp"

namespace peglab {
namespace {

std::vector<RolloutSample> costed(const std::vector<Eigen::VectorXd>& xs,
                                  double (*f)(const Eigen::VectorXd&)) {
  std::vector<RolloutSample> batch(xs.size());
  for (std::size_t k = 0; k < xs.size(); ++k) batch[k].cost = f(xs[k]);
  return batch;
}

double sphere(const Eigen::VectorXd& x) { return x.squaredNorm(); }

}  // namespace

TEST_CASE("cmaes_strategy_parameters_for_n_2_are_table_1s") {
  const CmaesParameters p = CmaesParameters::defaults(2);
  REQUIRE(p.lambda == 6);  // 4 + floor(3 ln 2) = 4 + 2
  REQUIRE(p.mu == 3);
  // w'_i = ln(3.5) - ln(i): positive for i <= 3, normalised to sum 1
  const double w1 = std::log(3.5), w2 = std::log(3.5 / 2), w3 = std::log(3.5 / 3);
  const double sum = w1 + w2 + w3;
  CHECK(p.weights[0] == doctest::Approx(w1 / sum).epsilon(1e-14));
  CHECK(p.weights[2] == doctest::Approx(w3 / sum).epsilon(1e-14));
  const double mu_eff = sum * sum / (w1 * w1 + w2 * w2 + w3 * w3);
  CHECK(p.mu_eff == doctest::Approx(mu_eff).epsilon(1e-14));
  CHECK(p.c_sigma == doctest::Approx((mu_eff + 2) / (2 + mu_eff + 5)).epsilon(1e-14));
  CHECK(p.c_c == doctest::Approx((4 + mu_eff / 2) / (2 + 4 + 2 * mu_eff / 2)).epsilon(1e-14));
  const double c1 = 2 / (3.3 * 3.3 + mu_eff);
  const double cmu = std::min(1 - c1, 2 * (mu_eff - 2 + 1 / mu_eff) / (16 + mu_eff));
  CHECK(p.c_1 == doctest::Approx(c1).epsilon(1e-14));
  CHECK(p.c_mu == doctest::Approx(cmu).epsilon(1e-14));
  // d_sigma: the max(0, ...) term is 0 for mu_eff < n + 2
  CHECK(p.d_sigma == doctest::Approx(1 + p.c_sigma).epsilon(1e-14));
  CHECK(p.chi_n == doctest::Approx(std::sqrt(2.0) * (1 - 1 / 8.0 + 1 / 84.0)).epsilon(1e-14));
  // negative weights: w'_4..6 scaled so that their magnitudes sum to min(alpha_mu^-,
  // alpha_mueff^-, alpha_posdef^-)
  const double n4 = std::log(3.5 / 4), n5 = std::log(3.5 / 5), n6 = std::log(3.5 / 6);
  const double neg = -(n4 + n5 + n6);
  const double mu_eff_minus = neg * neg / (n4 * n4 + n5 * n5 + n6 * n6);
  const double alpha =
      std::min({1 + c1 / cmu, 1 + 2 * mu_eff_minus / (mu_eff + 2), (1 - c1 - cmu) / (2 * cmu)});
  CHECK(p.weights[3] == doctest::Approx(alpha * n4 / neg).epsilon(1e-14));
  CHECK(p.weights.tail(3).sum() == doctest::Approx(-alpha).epsilon(1e-14));
}

TEST_CASE("cmaes_default_population_grows_with_the_log_of_n") {
  CHECK(CmaesParameters::defaults(10).lambda == 10);   // 4 + floor(6.91)
  CHECK(CmaesParameters::defaults(100).lambda == 17);  // 4 + floor(13.8)
  CHECK(CmaesParameters::defaults(5, 12).lambda == 12);
  CHECK(CmaesParameters::defaults(5, 12).mu == 6);
}

TEST_CASE("cmaes_asks_the_same_batch_until_told_and_is_reproducible") {
  CmaesConfig c;
  c.sigma = 0.3;
  Cmaes a(Eigen::Vector3d(1.0, -1.0, 0.5), c, StreamKey{7, 0, 0, 1});
  Cmaes b(Eigen::Vector3d(1.0, -1.0, 0.5), c, StreamKey{7, 0, 0, 1});
  Cmaes other(Eigen::Vector3d(1.0, -1.0, 0.5), c, StreamKey{8, 0, 0, 1});
  const auto first = a.ask();
  CHECK(first == a.ask());
  CHECK(first == b.ask());
  CHECK(first != other.ask());
  REQUIRE(first.size() == 7u);  // 4 + floor(3 ln 3)
  // before any update C = I: each sample is m + sigma z
  for (const Eigen::VectorXd& x : first) CHECK((x - a.parameters()).norm() < 0.3 * 6.0);
  a.tell(costed(first, sphere));
  b.tell(costed(first, sphere));
  CHECK(a.parameters() == b.parameters());
  CHECK(a.ask() == b.ask());
  CHECK(a.ask() != first);
}

TEST_CASE("cmaes_converges_on_a_rotated_ellipsoid_and_learns_its_shape") {
  // f = x^T H x with H's eigenvalues 1 and 100 along the diagonals: C must line up with
  // H^-1, i.e. its long axis along (1, -1)
  auto f = [](const Eigen::VectorXd& x) {
    const double u = (x[0] + x[1]) / std::sqrt(2.0), v = (x[0] - x[1]) / std::sqrt(2.0);
    return 100.0 * u * u + v * v;
  };
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    CmaesConfig c;
    c.sigma = 1.0;
    Cmaes es(Eigen::Vector2d(3.0, 1.0), c, StreamKey{seed, 0, 0, 0});
    for (int g = 0; g < 150; ++g) {
      const auto xs = es.ask();
      std::vector<RolloutSample> batch(xs.size());
      for (std::size_t k = 0; k < xs.size(); ++k) batch[k].cost = f(xs[k]);
      es.tell(batch);
    }
    CHECK(f(es.parameters()) < 1e-10);
    const Eigen::Matrix2d cov = es.covariance();
    const Eigen::Vector2d along(1.0, -1.0), across(1.0, 1.0);
    // variance along (1, -1) about 100 times that along (1, 1); a factor 10 either way
    const double ratio = along.dot(cov * along) / across.dot(cov * across);
    CHECK(ratio > 10.0);
    CHECK(ratio < 1000.0);
  }
}

TEST_CASE("cmaes_ranks_diverged_samples_last_and_needs_mu_usable_ones") {
  CmaesConfig c;
  c.sigma = 0.5;
  Cmaes es(Eigen::Vector2d(1.0, 1.0), c, StreamKey{3, 0, 0, 0});
  const auto xs = es.ask();  // lambda = 6, mu = 3
  std::vector<RolloutSample> batch = costed(xs, sphere);
  // a diverged sample with the lowest cost must not pull the mean
  batch[0].cost = -1e9;
  batch[0].diverged = true;
  batch[1].cost = std::numeric_limits<double>::quiet_NaN();
  const UpdateInfo info = es.tell(batch);
  CHECK(info.updated);
  CHECK(info.used == 4);
  CHECK(info.excluded == 2);
  // the new mean is a combination of the three best usable samples only
  std::vector<std::pair<double, std::size_t>> usable_costs;
  for (std::size_t k = 2; k < 6; ++k) usable_costs.emplace_back(batch[k].cost, k);
  std::sort(usable_costs.begin(), usable_costs.end());
  const CmaesParameters p = CmaesParameters::defaults(2);
  Eigen::Vector2d expected = Eigen::Vector2d(1.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    expected += p.weights[i] *
                (xs[usable_costs[static_cast<std::size_t>(i)].second] - Eigen::Vector2d(1.0, 1.0));
  }
  CHECK((es.parameters() - expected).norm() < 1e-12);

  // fewer usable than mu: no update, and theta stays finite
  const Eigen::VectorXd before = es.parameters();
  std::vector<RolloutSample> bad = costed(es.ask(), sphere);
  for (std::size_t k = 0; k < 4; ++k) bad[k].diverged = true;
  const UpdateInfo none = es.tell(bad);
  CHECK_FALSE(none.updated);
  CHECK(none.message.find("fewer than mu = 3") != std::string::npos);
  CHECK(es.parameters() == before);
  CHECK(es.parameters().allFinite());
}

TEST_CASE("cmaes_refuses_bad_settings_and_a_batch_of_the_wrong_size") {
  CmaesConfig c;
  c.sigma = 0.0;
  CHECK_THROWS_AS(Cmaes(Eigen::Vector2d(0, 0), c), InputError);
  c.sigma = 1.0;
  c.population = 1;
  CHECK_THROWS_AS(Cmaes(Eigen::Vector2d(0, 0), c), InputError);
  c.population = 0;
  CHECK_THROWS_AS(Cmaes(Eigen::VectorXd(), c), InputError);
  Cmaes es(Eigen::Vector2d(0, 0), c);
  CHECK_THROWS_AS(es.tell(std::vector<RolloutSample>(2)), RunError);
}

}  // namespace peglab
