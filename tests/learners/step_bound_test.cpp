// max_step (FD and REINFORCE): an update longer than max_step is shortened to it along
// the same direction; shorter updates, and max_step = 0, are eq. 21 as written.
#include <doctest/doctest.h>

#include <limits>

#include "peglab/core/errors.hpp"
#include "peglab/learners/finite_differences.hpp"
#include "peglab/learners/reinforce.hpp"

namespace peglab {
namespace {

// REINFORCE without a baseline on a hand batch: g = (2, 3) (reinforce_test.cpp works it
// out), so with eta = 0.5 the unbounded update is (-1, -1.5), of length sqrt(3.25).
std::vector<RolloutSample> hand_batch() {
  std::vector<RolloutSample> batch(2);
  batch[0].cost = 1.0;
  batch[0].score = Eigen::Vector2d(1.0, 0.0);
  batch[1].cost = 3.0;
  batch[1].score = Eigen::Vector2d(1.0, 2.0);
  return batch;
}

UpdateInfo reinforce_update(double max_step) {
  ReinforceConfig c;
  c.batch_size = 2;
  c.learning_rate = 0.5;
  c.baseline = Baseline::none;
  c.max_step = max_step;
  Reinforce learner(Eigen::Vector2d(1.0, 1.0), c);
  return learner.tell(hand_batch());
}

}  // namespace

TEST_CASE("reinforce_max_step_shortens_a_long_update_along_its_direction") {
  const Eigen::Vector2d unbounded(-1.0, -1.5);
  CHECK(reinforce_update(0.0).update.isApprox(unbounded));   // 0: eq. 32 as written
  CHECK(reinforce_update(10.0).update.isApprox(unbounded));  // shorter than the bound
  const UpdateInfo bounded = reinforce_update(0.5);
  CHECK(bounded.updated);
  CHECK(bounded.update.norm() == doctest::Approx(0.5));
  CHECK(bounded.update.isApprox(unbounded * (0.5 / unbounded.norm())));
  CHECK(bounded.gradient.isApprox(Eigen::Vector2d(2.0, 3.0)));  // the estimate is unchanged
  CHECK(bounded.message.find("max_step") != std::string::npos);
}

TEST_CASE("fd_max_step_shortens_a_long_update_along_its_direction") {
  // J(theta) = theta_0^2 + 3 theta_1 at theta = (1, 0): exact axis differences give
  // g = (2, 3); eta = 1 makes the update (-2, -3)
  auto update = [](double max_step) {
    FiniteDifferencesConfig c;
    c.delta = 0.1;
    c.learning_rate = 1.0;
    c.max_step = max_step;
    FiniteDifferences fd(Eigen::Vector2d(1.0, 0.0), c);
    std::vector<RolloutSample> batch;
    for (const Eigen::VectorXd& theta : fd.ask()) {
      RolloutSample s;
      s.cost = theta[0] * theta[0] + 3.0 * theta[1];
      batch.push_back(s);
    }
    return fd.tell(batch).update;
  };
  const Eigen::Vector2d unbounded(-2.0, -3.0);
  CHECK(update(0.0).isApprox(unbounded));
  const Eigen::VectorXd bounded = update(1.0);
  CHECK(bounded.norm() == doctest::Approx(1.0));
  CHECK(bounded.isApprox(unbounded / unbounded.norm()));
}

TEST_CASE("max_step_must_be_finite_and_not_negative") {
  ReinforceConfig r;
  r.max_step = -1.0;
  CHECK_THROWS_AS(Reinforce(Eigen::Vector2d::Zero(), r), InputError);
  FiniteDifferencesConfig f;
  f.max_step = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(FiniteDifferences(Eigen::Vector2d::Zero(), f), InputError);
}

}  // namespace peglab
