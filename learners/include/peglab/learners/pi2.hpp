#pragma once
// PI^2, Policy Improvement with Path Integrals (Theodorou, Buchli & Schaal 2010), in the
// form of DESIGN.md section 4, for K rollouts k of T steps i with parameter-space
// exploration (theta + eps_i at every step, seed eq. 8).
//
// The parameters are split into groups, consecutive blocks of theta, one per controlled
// DOF, each with its own basis b and control cost matrix R (default control_cost * I).
// For each group and step:
//
//   M_i = R^-1 b_i b_i^T / (b_i^T R^-1 b_i)                       (eq. 49; M_i = 0 if b_i = 0)
//
// The path cost of rollout k from step i on, a reverse cumulative sum (the control term
// summed over the groups, the terminal cost added at the last step):
//
//   S_{i,k} = sum_{j>=i} q_{j,k} + 1/2 sum_{j>=i} (theta + M_j eps_j)^T R (theta + M_j eps_j)
//             + terminal_k
//
// The probability of each rollout at each step i, normalised over the K rollouts at that
// step (eq. 50 with eq. 54's lambda-free form):
//
//   P_{i,k} = exp(-h (S_{i,k} - min_k S_i) / (max_k S_i - min_k S_i)) / sum_k (same)
//
//   ERRATUM 1 of the seed: eq. 50's prose is reversed; a LOWER path cost gives a HIGHER
//   probability (the exponent is -h times the normalised cost). When max = min the weights
//   are uniform, 1/K.
//
// The update at each step, one group at a time, P shared across the groups (eq. 51):
//
//   dtheta_i = sum_k P_{i,k} M_{i,k} eps_{i,k}
//
// and its time average per parameter j, with raw activations psi_{j,i} (eq. 52):
//
//   [dtheta]_j = sum_i (T - i) psi_{j,i} [dtheta_i]_j / sum_i (T - i) psi_{j,i}
//
//   ERRATUM 2 of the seed: eq. 52's denominator is a sum over the time steps, as here (the
//   report writes a single term). A parameter whose weights all vanish gets [dtheta]_j = 0.
//   The activations are a function of time only; the mean over the kept rollouts is used.
//
// Update (eq. 53): theta <- theta + dtheta (no learning rate).
//
// Divergence: diverged samples, and samples with any non-finite number in the fields used,
// are left out; K is the number kept. If none is kept, there is no update.

#include "peglab/learners/learner.hpp"

namespace peglab {

struct Pi2Config {
  int batch_size = 5;         ///< K rollouts per update (Table 1, Fig. 5)
  double h = 10.0;            ///< eq. 54 (Table 1)
  double control_cost = 1.0;  ///< R = control_cost * I in every group (Table 1: R = 1)
  /// Sizes of consecutive parameter blocks, one per controlled DOF; empty: one block of n.
  std::vector<int> groups;
  /// Optional R per group (symmetric positive definite, size of the group); overrides
  /// control_cost when not empty.
  std::vector<Eigen::MatrixXd> control_cost_matrices;
};

class Pi2 final : public Learner {
 public:
  /// Throws InputError on an empty or non-finite initial, batch_size < 1, h < 0, a negative
  /// control_cost, groups that do not sum to n, or an R that is not positive definite.
  /// control_cost = 0 is allowed: no control cost, and M = b b^T / b^T b, its R -> 0 limit.
  Pi2(Eigen::VectorXd initial, Pi2Config config);

  std::vector<Eigen::VectorXd> ask() override;
  UpdateInfo tell(const std::vector<RolloutSample>& batch) override;
  const Eigen::VectorXd& parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& theta) override;
  int iteration() const override { return iteration_; }
  std::string_view name() const override { return "pi2"; }
  const Pi2Config& config() const { return config_; }

  /// M = R^-1 b b^T / (b^T R^-1 b), and 0 when b^T R^-1 b = 0 (b = 0).
  static Eigen::MatrixXd projection(const Eigen::VectorXd& b, const Eigen::MatrixXd& r_inverse);
  /// P (K x T) from the path costs S (K x T): column i holds the weights at step i.
  static Eigen::MatrixXd probabilities(const Eigen::MatrixXd& path_costs, double h);
  /// The normalised time weights (T x n) from raw activations (T x n): column j is
  /// (T - i) psi_{j,i} / sum_i (T - i) psi_{j,i}; a column whose sum is 0 stays 0.
  static Eigen::MatrixXd time_weights(const Eigen::MatrixXd& activation);
  /// S (K x T) of the given samples (all usable, with T x n records) at the current theta.
  Eigen::MatrixXd path_costs(const std::vector<const RolloutSample*>& samples) const;

 private:
  Eigen::VectorXd theta_;
  Pi2Config config_;
  std::vector<int> offsets_;        // first parameter of each group
  std::vector<Eigen::MatrixXd> r_;  // R per group
  // R^-1 per group, up to a scale (M does not depend on it): I for R = control_cost * I
  std::vector<Eigen::MatrixXd> r_inverse_;
  int iteration_ = 0;
};

}  // namespace peglab
