#pragma once
// From a DMP's or linear Gaussian policy's trajectory to the RolloutSample a learner sees:
// what their learnable entries (learnable.hpp) return from SampledPolicy::sample. The
// learners themselves see RolloutSample only.
//
// DMP (policies/dmp.hpp). The learned parameters are the weights of a chosen list of
// DOFs, concatenated in that order: theta = [theta_{d0}; theta_{d1}; ...], p numbers
// each (n = dofs.size() p). The seed learns {y, theta} with p = 1, so n = 2 and the PI^2
// groups are {1, 1}. DmpPolicy's record, per DOF d, is the noise (p numbers for parameter
// exploration, 1 for action exploration) then b_d (p numbers). From it:
//   - action exploration (eq. 13, 15): a_d ~ N(mu_d + b_d^T theta_d, sigma^2), so
//     score_{d,j} = sum_t b_{d,j,t} eps_{d,t} / sigma^2;
//   - parameter exploration (eq. 8, 10): a_d ~ N(mu_d + b_d^T theta_d, sigma^2 b_d^T b_d), so
//     score_d = sum_t (b_{d,t}^T eps_{d,t}) b_{d,t} / (sigma^2 b_{d,t}^T b_{d,t}) (0 where
//     b = 0), and noise/basis rows t hold eps_{d,t} and b_{d,t} for PI^2;
//   - activation (either mode): raw psi_{j,t} = exp(-h_j (z_t - c_j)^2), z_t the policy's
//     phase at step t (not recorded: a function of the step only).
// The score is left empty when there is no exploration or the variance is 0 (it does not
// exist); noise is left empty unless the exploration is in parameter space.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "peglab/core/rollout.hpp"
#include "peglab/core/sample.hpp"
#include "peglab/policies/dmp.hpp"
#include "peglab/policies/linear_gaussian.hpp"

namespace peglab {

/// theta of the learned DOFs (n = dofs.size() * p).
Eigen::VectorXd dmp_parameters(const DmpPolicy& policy, const std::vector<Dof>& dofs);
/// Sets the weights of the learned DOFs from theta. Throws InputError on a wrong size or NaN.
void set_dmp_parameters(DmpPolicy& policy, const std::vector<Dof>& dofs,
                        const Eigen::VectorXd& theta);
/// The PI^2 groups {p, p, ...}, one per learned DOF.
std::vector<int> dmp_parameter_groups(const DmpPolicy& policy, const std::vector<Dof>& dofs);
/// Raw activations psi_j = exp(-h_j (z - c_j)^2), j = 0..p-1 (eq. 7, not normalised).
void dmp_raw_activations(const DmpConfig& config, double z, double* out);

/// The exploration fields (score, noise, basis, activation; rows t = 0..steps-1, columns
/// the learned parameters) and `diverged` of a DmpPolicy trajectory. Call it after the
/// rollout, before the policy begins another episode (the phase is the episode's).
RolloutSample dmp_exploration_sample(const DmpPolicy& policy, const Trajectory& trajectory,
                                     const std::vector<Dof>& dofs);

/// What a DMP rollout's costs are made of.
struct DmpCostSpec {
  std::vector<Dof> learned{Dof::y, Dof::theta};  ///< the learned DOFs (seed section 5.1.1)
  /// DOFs in q_t: by default the whole pose, whose distance from the goal decides success.
  std::vector<Dof> cost_dofs{Dof::x, Dof::y, Dof::theta};
  double state_cost = 100.0;   ///< Q (Table 1)
  double control_cost = 1.0;   ///< R = control_cost * I (Table 1)
  double terminal_cost = 0.0;  ///< weight of Q-style |s_T - g| added once at the end (PI^2)
};

/// dmp_exploration_sample plus the costs:
///   cost: eq. 11-12 for parameter exploration, eq. 16-17 otherwise (costs.hpp);
///   step_costs: q_t of the state each step reaches, s_1..s_T (s_0 is the same in every
///     rollout, so it changes no PI^2 weight, and s_T, the one that matters, is counted);
///   terminal_cost: spec.terminal_cost * sum_{d in cost_dofs} |s_{T,d} - g_d|.
/// With a task's declared state costs (task_costs = declared_state_costs(task, trajectory):
/// c_0..c_T) these replace sum_{d in cost_dofs} |s_{t,d} - g_d|: q_t = Q c_t and the
/// terminal term is terminal_cost c_T; the control term is unchanged.
RolloutSample dmp_sample(const DmpPolicy& policy, const Trajectory& trajectory, const State& goal,
                         const DmpCostSpec& spec,
                         const std::optional<Eigen::VectorXd>& task_costs = std::nullopt);

/// A LinearGaussianPolicy trajectory's sample: cost eq. 2-3 (squared_distance_cost), or
/// the sum of the task's declared state costs when given; score
/// LinearGaussianPolicy::score (empty if a variance is 0), diverged.
RolloutSample linear_gaussian_sample(
    const LinearGaussianPolicy& policy, const Trajectory& trajectory, const State& goal,
    const std::optional<Eigen::VectorXd>& task_costs = std::nullopt);

}  // namespace peglab
