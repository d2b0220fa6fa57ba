#pragma once
// What one rollout tells a learner, and what a learner needs its rollouts to carry: the
// vocabulary between learnable policies (policy.hpp), which turn their rollouts into
// these numbers, and learners (peglab/learners/learner.hpp), which see nothing else.

#include <Eigen/Core>

namespace peglab {

/// What one rollout tells a learner. Each learner reads only the fields it needs:
/// FD, PI^BB, CEM and CMA-ES read cost; REINFORCE cost and score; PI^2 step_costs,
/// terminal_cost, noise, basis and activation (cost only for UpdateInfo::mean_cost).
struct RolloutSample {
  double cost = 0.0;           ///< C(tau), the total cost of the rollout
  Eigen::VectorXd score;       ///< sum_t grad_theta log pi(a_t|s_t) (REINFORCE), size n
  Eigen::VectorXd step_costs;  ///< q_t, t = 0..T-1 (PI^2 state cost per step, no control cost)
  double terminal_cost = 0.0;  ///< (PI^2) added to the last step's cost-to-go
  Eigen::MatrixXd noise;       ///< T x n: eps_t of each parameter (PI^2, parameter exploration)
  Eigen::MatrixXd basis;       ///< T x n: b_t entry multiplying each parameter (PI^2)
  Eigen::MatrixXd activation;  ///< T x n: raw psi_{j,t} of each parameter's basis (PI^2)
  bool diverged = false;       ///< flagged by the rollout's divergence guard
};

/// What a learner needs its rollouts to carry. Declared by its LearnerEntry; a learnable
/// policy declares which needs it serves, so a learning run sets the policy's exploration
/// up, or refuses the pair, without knowing either by name.
enum class SampleNeeds {
  cost,             ///< C(tau) of noise-free rollouts (FD, the black-box learners)
  score,            ///< C(tau) and the score of a stochastic policy (REINFORCE)
  parameter_noise,  ///< per-step costs and parameter-space exploration records (PI^2)
};

/// What a need asks of a policy's rollouts, in words (for messages and `peglab list`).
const char* describe_needs(SampleNeeds needs);

}  // namespace peglab
