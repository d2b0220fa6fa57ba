#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "peglab/core/errors.hpp"
#include "peglab/learners/finite_differences.hpp"
#include "peglab/learners/pi2.hpp"
#include "peglab/learners/reinforce.hpp"

namespace peglab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

RolloutSample diverged_sample() {
  RolloutSample s;
  s.cost = kNaN;
  s.diverged = true;
  return s;
}

std::vector<RolloutSample> fd_batch(const double (&costs)[4]) {
  std::vector<RolloutSample> batch(4);
  for (int k = 0; k < 4; ++k) batch[static_cast<std::size_t>(k)].cost = costs[k];
  return batch;
}

}  // namespace

TEST_CASE("fd_gives_a_diverged_estimate_the_worst_clean_cost") {
  // estimates: (theta + d e0) diverged, (theta - d e0) 3, (theta + d e1) 7, (theta - d e1) 2
  // penalty = worst clean J-hat = 7: DeltaJ = [7 - 3, 7 - 2] = [4, 5], g = DeltaJ / (2 delta)
  FiniteDifferencesConfig c;
  c.delta = 0.5;
  c.learning_rate = 0.1;
  FiniteDifferences fd(Eigen::Vector2d::Zero(), c);
  std::vector<RolloutSample> batch = fd_batch({0, 3, 7, 2});
  batch[0] = diverged_sample();
  const UpdateInfo info = fd.tell(batch);
  CHECK(info.updated);
  CHECK(info.excluded == 1);
  CHECK(info.gradient.isApprox(Eigen::Vector2d(4.0, 5.0)));
  CHECK(fd.parameters().isApprox(Eigen::Vector2d(-0.4, -0.5)));
  CHECK(info.mean_cost == doctest::Approx(4.0));  // over the 3 clean rollouts
  CHECK(!info.message.empty());
}

TEST_CASE("fd_uses_a_fixed_divergence_penalty_when_given_and_drops_rows_diverged_on_both_sides") {
  FiniteDifferencesConfig c;
  c.delta = 0.5;
  c.learning_rate = 0.0;
  c.divergence_penalty = 100.0;
  FiniteDifferences fd(Eigen::Vector2d::Zero(), c);
  std::vector<RolloutSample> batch = fd_batch({0, 3, 7, 2});
  batch[0] = diverged_sample();
  CHECK(fd.tell(batch).gradient.isApprox(Eigen::Vector2d(97.0, 5.0)));
  // both sides of perturbation 0 diverge: its row is dropped; the minimum-norm solution
  // leaves g_0 = 0 and g_1 = 5
  batch = fd_batch({0, 0, 7, 2});
  batch[0] = diverged_sample();
  batch[1] = diverged_sample();
  const UpdateInfo info = fd.tell(batch);
  CHECK(info.gradient.allFinite());
  CHECK(info.gradient[0] == doctest::Approx(0.0));
  CHECK(info.gradient[1] == doctest::Approx(5.0));
}

TEST_CASE("fd_treats_a_non_finite_cost_as_diverged_and_skips_when_everything_diverged") {
  FiniteDifferencesConfig c;
  c.learning_rate = 1.0;
  FiniteDifferences fd(Eigen::Vector2d(1.0, 2.0), c);
  std::vector<RolloutSample> batch = fd_batch({kInf, 3, 7, 2});  // not flagged, but infinite
  const UpdateInfo info = fd.tell(batch);
  CHECK(info.excluded == 1);
  CHECK(fd.parameters().allFinite());
  std::vector<RolloutSample> all(4, diverged_sample());
  const Eigen::VectorXd before = fd.parameters();
  const UpdateInfo none = fd.tell(all);
  CHECK_FALSE(none.updated);
  CHECK(std::isnan(none.mean_cost));
  CHECK(fd.parameters() == before);
  CHECK(none.message.find("no update") != std::string::npos);
}

TEST_CASE("reinforce_leaves_out_diverged_and_non_finite_samples") {
  ReinforceConfig c;
  c.batch_size = 4;
  c.learning_rate = 1.0;
  c.baseline = Baseline::none;
  Reinforce learner(Eigen::Vector2d::Zero(), c);
  std::vector<RolloutSample> batch(4);
  batch[0].cost = 2.0;
  batch[0].score = Eigen::Vector2d(1.0, 0.0);
  batch[1] = diverged_sample();
  batch[1].score = Eigen::Vector2d(kNaN, kNaN);
  batch[2].cost = 4.0;
  batch[2].score = Eigen::Vector2d(0.0, 1.0);
  batch[3].cost = 1.0;
  batch[3].score = Eigen::Vector2d(kInf, 0.0);  // not flagged, but a non-finite score
  const UpdateInfo info = learner.tell(batch);
  CHECK(info.used == 2);
  CHECK(info.excluded == 2);
  // over the two kept: g = ((2)(1, 0) + (4)(0, 1)) / 2 = (1, 2)
  CHECK(info.gradient.isApprox(Eigen::Vector2d(1.0, 2.0)));
  CHECK(learner.parameters().isApprox(Eigen::Vector2d(-1.0, -2.0)));
  const UpdateInfo none = learner.tell(std::vector<RolloutSample>(4, diverged_sample()));
  CHECK_FALSE(none.updated);
  CHECK(learner.parameters().isApprox(Eigen::Vector2d(-1.0, -2.0)));
}

TEST_CASE("an_overflowing_update_never_reaches_theta") {
  ReinforceConfig c;
  c.batch_size = 2;
  c.learning_rate = 1e10;
  c.baseline = Baseline::none;
  Reinforce learner(Eigen::Vector2d::Zero(), c);
  std::vector<RolloutSample> batch(2);
  for (RolloutSample& s : batch) {
    s.cost = 1e300;
    s.score = Eigen::Vector2d(1e300, 1.0);  // C score overflows to inf
  }
  const UpdateInfo info = learner.tell(batch);
  CHECK_FALSE(info.updated);
  CHECK(learner.parameters().isZero());
  CHECK(info.update.allFinite());
  CHECK(!info.message.empty());
  // a finite gradient whose step overflows theta is refused too
  batch[0].score = Eigen::Vector2d(1e8, 0.0);
  batch[1].score = Eigen::Vector2d(1e8, 0.0);
  batch[0].cost = batch[1].cost = 1e295;
  const UpdateInfo step = learner.tell(batch);
  CHECK_FALSE(step.updated);
  CHECK(learner.parameters().allFinite());
}

TEST_CASE("pi2_leaves_out_diverged_samples_and_equals_the_batch_without_them") {
  auto sample = [](double q0, double eps0) {
    RolloutSample s;
    s.step_costs = Eigen::Vector2d(q0, 1.0);
    s.noise = Eigen::MatrixXd::Constant(2, 1, eps0);
    s.basis = Eigen::MatrixXd::Constant(2, 1, 1.0);
    s.activation = Eigen::MatrixXd::Constant(2, 1, 1.0);
    return s;
  };
  Pi2Config three;
  three.batch_size = 3;
  Pi2Config two;
  two.batch_size = 2;
  Pi2 a(Eigen::VectorXd::Zero(1), three);
  Pi2 b(Eigen::VectorXd::Zero(1), two);
  RolloutSample bad = sample(kNaN, kNaN);
  bad.diverged = true;
  bad.cost = kNaN;
  RolloutSample unflagged = sample(0.0, 1.0);
  unflagged.noise(1, 0) = kNaN;  // NaN noise, not flagged: left out too
  const UpdateInfo ia = a.tell({sample(1.0, 0.5), bad, sample(2.0, -0.5)});
  const UpdateInfo ib = b.tell({sample(1.0, 0.5), sample(2.0, -0.5)});
  CHECK(ia.used == 2);
  CHECK(ia.update.isApprox(ib.update));
  CHECK(a.parameters().allFinite());
  const UpdateInfo ic = a.tell({sample(1.0, 0.5), unflagged, sample(2.0, -0.5)});
  CHECK(ic.excluded == 1);
  CHECK(a.parameters().allFinite());
  const Eigen::VectorXd before = a.parameters();
  const UpdateInfo none = a.tell({bad, bad, bad});
  CHECK_FALSE(none.updated);
  CHECK(a.parameters() == before);
}

TEST_CASE("set_parameters_refuses_nan_and_wrong_sizes") {
  Reinforce r(Eigen::Vector2d::Zero(), ReinforceConfig{});
  CHECK_THROWS_AS(r.set_parameters(Eigen::Vector2d(kNaN, 0.0)), InputError);
  CHECK_THROWS_AS(r.set_parameters(Eigen::Vector3d::Zero()), InputError);
  FiniteDifferences fd(Eigen::Vector2d::Zero(), FiniteDifferencesConfig{});
  CHECK_THROWS_AS(fd.set_parameters(Eigen::Vector2d(0.0, kInf)), InputError);
  Pi2 pi2(Eigen::Vector2d::Zero(), Pi2Config{});
  CHECK_THROWS_AS(pi2.set_parameters(Eigen::Vector2d(kNaN, kNaN)), InputError);
  CHECK_THROWS_AS(Reinforce(Eigen::Vector2d(kNaN, 0.0), ReinforceConfig{}), InputError);
}

}  // namespace peglab
