#include <doctest/doctest.h>

#include <cmath>

#include "peglab/core/errors.hpp"
#include "peglab/policies/costs.hpp"
#include "peglab/policies/samples.hpp"
#include "trajectories.hpp"

namespace peglab {
namespace {

const std::vector<Dof> kLearned{Dof::y, Dof::theta};

DmpConfig two_basis_config(Exploration exploration) {
  DmpConfig c;
  c.centres = {0.9, 0.4};
  c.widths = {3.0, 5.0};
  c.weights = {std::vector<double>{0.0, 0.0}, std::vector<double>{0.5, -0.2},
               std::vector<double>{0.1, 0.3}};
  c.exploration = exploration;
  c.variance = 0.04;
  return c;
}

// sum_t log pi(a_t | s_t; theta') for the learned DOFs, up to terms free of theta', with
// the mean from a noise-free DMP with weights theta' and the variance of the mode
// (sigma^2 for action exploration, sigma^2 b^T b for parameter exploration)
double log_likelihood(const DmpConfig& base, const Eigen::VectorXd& theta, const Trajectory& tr,
                      const EpisodeSpec& e) {
  DmpConfig c = base;
  const Exploration mode = c.exploration;
  c.exploration = Exploration::none;
  DmpPolicy mean(c);
  set_dmp_parameters(mean, kLearned, theta);
  mean.begin_episode(e);
  RandomStream unused(StreamKey{});
  double sum = 0.0;
  for (int t = 0; t < tr.steps; ++t) {
    const Action mu = mean.act(t, tr.states[static_cast<std::size_t>(t)], unused, nullptr);
    for (Dof dof : kLearned) {
      const int d = static_cast<int>(dof);
      double var = base.variance;
      if (mode == Exploration::parameter) {
        const double* b = mean.basis(dof, t);
        var *= b[0] * b[0] + b[1] * b[1];
      }
      const double r = tr.actions[static_cast<std::size_t>(t)][d] - mu[d];
      sum -= 0.5 * r * r / var;
    }
  }
  return sum;
}

void check_score_against_numerical_derivative(Exploration mode) {
  const DmpConfig c = two_basis_config(mode);
  DmpPolicy policy(c);
  const EpisodeSpec e = test::peg_like_episode(40);
  const Trajectory tr = test::fake_rollout(policy, e, StreamKey{2, 0, 0, 0});
  const RolloutSample s = dmp_exploration_sample(policy, tr, kLearned);
  const Eigen::VectorXd theta = dmp_parameters(policy, kLearned);
  REQUIRE(theta.size() == 4);
  REQUIRE(s.score.size() == 4);
  const Eigen::VectorXd numeric = test::central_differences(
      [&](const Eigen::VectorXd& t) { return log_likelihood(c, t, tr, e); }, theta, 1e-4);
  for (int i = 0; i < 4; ++i) CHECK(s.score[i] == doctest::Approx(numeric[i]).epsilon(1e-6));
  CHECK(s.score.norm() > 1.0);  // not trivially zero
}

}  // namespace

TEST_CASE("dmp_parameters_are_the_learned_dofs_weights_concatenated") {
  DmpPolicy policy(two_basis_config(Exploration::none));
  const Eigen::VectorXd theta = dmp_parameters(policy, kLearned);
  CHECK(theta.isApprox(Eigen::Vector4d(0.5, -0.2, 0.1, 0.3)));
  CHECK(dmp_parameter_groups(policy, kLearned) == std::vector<int>{2, 2});
  set_dmp_parameters(policy, kLearned, Eigen::Vector4d(1, 2, 3, 4));
  CHECK(policy.config().weights[1] == std::vector<double>{1, 2});
  CHECK(policy.config().weights[2] == std::vector<double>{3, 4});
  CHECK(policy.config().weights[0] == std::vector<double>{0, 0});
  CHECK_THROWS_AS(set_dmp_parameters(policy, kLearned, Eigen::Vector2d(1, 2)), InputError);
}

TEST_CASE("dmp_action_exploration_score_is_the_log_likelihood_gradient_eq15") {
  check_score_against_numerical_derivative(Exploration::action);
}

TEST_CASE("dmp_parameter_exploration_score_is_the_log_likelihood_gradient_eq10") {
  check_score_against_numerical_derivative(Exploration::parameter);
}

TEST_CASE("dmp_parameter_exploration_sample_holds_the_recorded_noise_basis_and_raw_activations") {
  const DmpConfig c = two_basis_config(Exploration::parameter);
  DmpPolicy policy(c);
  const EpisodeSpec e = test::peg_like_episode(30);
  const Trajectory tr = test::fake_rollout(policy, e, StreamKey{3, 0, 0, 0});
  const RolloutSample s = dmp_exploration_sample(policy, tr, kLearned);
  REQUIRE(s.noise.rows() == 30);
  REQUIRE(s.noise.cols() == 4);
  REQUIRE(tr.record_width == 12);  // per DOF: eps (2) then b (2)
  for (int t : {0, 7, 29}) {
    const double* r = tr.record(t);
    // learned DOF y is record block 1, theta block 2; each block is [eps_0, eps_1, b_0, b_1]
    CHECK(s.noise(t, 0) == r[4]);
    CHECK(s.noise(t, 1) == r[5]);
    CHECK(s.basis(t, 0) == r[6]);
    CHECK(s.noise(t, 3) == r[9]);
    CHECK(s.basis(t, 3) == r[11]);
    CHECK(s.basis(t, 2) == policy.basis(Dof::theta, t)[0]);
    // raw psi_j = exp(-h_j (z_t - c_j)^2), z_t = z_T^(t / T)
    const double z = std::pow(0.01, t / 30.0);
    const double psi0 = std::exp(-3.0 * (z - 0.9) * (z - 0.9));
    const double psi1 = std::exp(-5.0 * (z - 0.4) * (z - 0.4));
    CHECK(s.activation(t, 0) == doctest::Approx(psi0).epsilon(1e-12));
    CHECK(s.activation(t, 1) == doctest::Approx(psi1).epsilon(1e-12));
    CHECK(s.activation(t, 2) == doctest::Approx(psi0).epsilon(1e-12));
    CHECK(s.activation(t, 3) == doctest::Approx(psi1).epsilon(1e-12));
  }
}

TEST_CASE("dmp_without_exploration_has_no_score_and_no_noise") {
  DmpPolicy policy(two_basis_config(Exploration::none));
  const EpisodeSpec e = test::peg_like_episode(10);
  const Trajectory tr = test::fake_rollout(policy, e, StreamKey{});
  const RolloutSample s = dmp_exploration_sample(policy, tr, kLearned);
  CHECK(s.score.size() == 0);
  CHECK(s.noise.size() == 0);
  CHECK(s.basis(4, 1) == policy.basis(Dof::y, 4)[1]);
}

TEST_CASE("dof_distance_costs_eq12_by_hand") {
  Trajectory tr;
  tr.steps = 2;
  tr.states.resize(3, State::Zero());
  tr.states[0] << 1.0, -2.0, 0.5, 0, 0, 0;
  tr.states[1] << 0.5, 1.0, 0.0, 0, 0, 0;
  tr.states[2] << 0.0, 0.25, -1.0, 0, 0, 0;
  const State goal = State::Zero();
  // Q = 10, DOFs x and y: q = 10 [1 + 2, 0.5 + 1, 0 + 0.25]
  const Eigen::VectorXd q = dof_distance_costs(tr, goal, {Dof::x, Dof::y}, 10.0);
  CHECK(q.isApprox(Eigen::Vector3d(30.0, 15.0, 2.5)));
  CHECK(action_exploration_control_cost(Eigen::Vector2d(1.0, 2.0), 0.5, 3) ==
        doctest::Approx(3 * 0.5 * 5.0));
  Eigen::MatrixXd noise(2, 2);
  noise << 1.0, 0.0, -1.0, 1.0;
  // (theta + eps_t) = (2, 2), (0, 3): 0.5 (8 + 9)
  CHECK(parameter_exploration_control_cost(Eigen::Vector2d(1.0, 2.0), noise, 0.5) ==
        doctest::Approx(8.5));
}

TEST_CASE("dmp_sample_costs_eq16_and_eq11") {
  const EpisodeSpec e = test::peg_like_episode(3);
  for (Exploration mode : {Exploration::action, Exploration::parameter}) {
    DmpConfig c;
    c.weights = {std::vector<double>{0.0}, std::vector<double>{2.0}, std::vector<double>{0.0}};
    c.exploration = mode;
    c.variance = 0.25;
    DmpPolicy policy(c);
    const Trajectory tr = test::fake_rollout(policy, e, StreamKey{8, 0, 0, 0});
    DmpCostSpec spec;
    spec.learned = {Dof::y};
    spec.cost_dofs = {Dof::y};
    spec.state_cost = 10.0;
    spec.control_cost = 0.5;
    spec.terminal_cost = 2.0;
    const RolloutSample s = dmp_sample(policy, tr, e.goal, spec);
    double q_sum = 0.0;
    Eigen::VectorXd q(3);
    for (int t = 0; t <= 3; ++t) {
      const double qt = 10.0 * std::abs(tr.states[static_cast<std::size_t>(t)][1] + 9.0);
      q_sum += qt;
      if (t > 0) q[t - 1] = qt;
    }
    double control = 0.0;
    if (mode == Exploration::action) {
      control = 3 * 0.5 * 4.0;  // eq. 16: T R theta^2
    } else {
      for (int t = 0; t < 3; ++t) {
        const double u = 2.0 + tr.record(t)[2];  // y block [eps, b] starts at 2
        control += 0.5 * u * u;                  // eq. 11: R (theta + eps_t)^2
      }
    }
    CHECK(s.cost == doctest::Approx(q_sum + control));
    CHECK(s.step_costs.isApprox(q));  // q of s_1..s_T
    CHECK(s.terminal_cost == doctest::Approx(2.0 * std::abs(tr.states[3][1] + 9.0)));
    CHECK_FALSE(s.diverged);
  }
}

TEST_CASE("a_tasks_declared_state_costs_replace_the_seeds_state_terms_only") {
  const EpisodeSpec e = test::peg_like_episode(3);
  DmpConfig c;
  c.weights = {std::vector<double>{0.0}, std::vector<double>{2.0}, std::vector<double>{0.0}};
  c.exploration = Exploration::action;
  c.variance = 0.25;
  DmpPolicy policy(c);
  const Trajectory tr = test::fake_rollout(policy, e, StreamKey{8, 0, 0, 0});
  DmpCostSpec spec;
  spec.learned = {Dof::y};
  spec.state_cost = 10.0;
  spec.control_cost = 0.5;
  spec.terminal_cost = 2.0;
  Eigen::VectorXd declared(4);
  declared << 1.0, 3.0, 5.0, 7.0;  // c_0..c_3, unlike any function of the states
  const RolloutSample seed_form = dmp_sample(policy, tr, e.goal, spec);
  const RolloutSample s = dmp_sample(policy, tr, e.goal, spec, declared);
  CHECK(s.cost == doctest::Approx(10.0 * 16.0 + 3 * 0.5 * 4.0));  // Q sum c_t + eq. 16
  CHECK(s.step_costs.isApprox(Eigen::Vector3d(30.0, 50.0, 70.0)));
  CHECK(s.terminal_cost == doctest::Approx(2.0 * 7.0));
  CHECK(s.score == seed_form.score);  // exploration fields are untouched
  CHECK(s.basis == seed_form.basis);
  CHECK_THROWS_AS(dmp_sample(policy, tr, e.goal, spec, Eigen::VectorXd(declared.head(3))),
                  RunError);

  LinearGaussianConfig lc;
  LinearGaussianPolicy linear(lc);
  const Trajectory lt = test::fake_rollout(linear, e, StreamKey{9, 0, 0, 0});
  CHECK(linear_gaussian_sample(linear, lt, e.goal, declared).cost == 16.0);
  CHECK(linear_gaussian_sample(linear, lt, e.goal).cost == squared_distance_cost(lt, e.goal));
}

TEST_CASE("samples_carry_the_divergence_flag") {
  DmpPolicy policy(two_basis_config(Exploration::action));
  const EpisodeSpec e = test::peg_like_episode(5);
  Trajectory tr = test::fake_rollout(policy, e, StreamKey{});
  tr.diverged = true;
  tr.diverged_at = 4;
  CHECK(dmp_exploration_sample(policy, tr, kLearned).diverged);
}

}  // namespace peglab
