#pragma once
// The seed's linear stochastic policy (eq. 1):
//
//   a ~ N(Theta (s - g), Sigma),   Theta in R^{3x6},   Sigma = diag(variance)
//
// Theta starts at the PD controller [-K I3 | -D I3] unless given, so with zero noise the
// policy is PdPolicy. Its log-density gradient (DESIGN section 4) is
//
//   grad_Theta log pi(a|s) = Sigma^-1 (a - Theta (s - g)) (s - g)^T = Sigma^-1 eps (s - g)^T.
//
// The learned parameters are Theta flattened row-major: parameter 6 r + c is Theta(r, c).
// Record per step (width 9): eps (3 numbers: Fx, Fy, torque), then the feature s - g
// (6 numbers). A variance of 0 draws no noise on that action (eps = 0); the score then
// does not exist and score() refuses.

#include <Eigen/Core>
#include <optional>

#include "peglab/core/policy.hpp"

namespace peglab {

using Gains = Eigen::Matrix<double, 3, 6>;

struct LinearGaussianConfig {
  double stiffness = 1.0;      ///< K of the initial Theta [N/m, N m/rad]
  double damping = 0.5;        ///< D of the initial Theta [N s/m, N m s/rad]
  std::optional<Gains> gains;  ///< Theta; when empty, [-K I3 | -D I3]
  /// Diagonal of Sigma [N^2, N^2, (N m)^2], each >= 0 (Table 2: Sigma = 10 I).
  Eigen::Vector3d variance = Eigen::Vector3d::Constant(10.0);
};

class LinearGaussianPolicy final : public Policy {
 public:
  static constexpr int kParameterCount = 18;
  static constexpr int kRecordWidth = 9;

  /// Throws InputError on a negative or non-finite variance or non-finite gains.
  explicit LinearGaussianPolicy(LinearGaussianConfig config);

  void begin_episode(const EpisodeSpec& episode) override { goal_ = episode.goal; }
  Action act(int step, const State& s, RandomStream& rng, double* record) override;
  int record_width() const override { return kRecordWidth; }
  std::vector<std::string> record_fields() const override;

  const Gains& gains() const { return gains_; }
  const Eigen::Vector3d& variance() const { return variance_; }
  /// Theta flattened row-major (18 numbers).
  Eigen::VectorXd parameters() const;
  /// Sets Theta from 18 numbers, row-major. Throws InputError on a wrong size or NaN.
  void set_parameters(const Eigen::VectorXd& theta);

  /// log pi(a|s) for the current Theta and the goal of the current episode (every
  /// variance must be > 0).
  double log_density(const Action& a, const State& s) const;
  /// sum_t grad_Theta log pi(a_t|s_t) = sum_t Sigma^-1 eps_t (s_t - g)^T, flattened
  /// row-major (18 numbers), from `steps` records of this policy (records row-major,
  /// kRecordWidth each, as in Trajectory::records). Throws InputError if a variance is 0.
  Eigen::VectorXd score(const double* records, int steps) const;

 private:
  Gains gains_;
  Eigen::Vector3d variance_;
  Eigen::Vector3d sigma_;  // sqrt(variance)
  State goal_ = State::Zero();
};

/// The "linear_gaussian" PolicyEntry (parameters stiffness, damping, variance), for
/// register_builtin_policies' caller to add.
PolicyEntry linear_gaussian_policy_entry();

}  // namespace peglab
