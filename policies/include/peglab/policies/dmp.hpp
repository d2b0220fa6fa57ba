#pragma once
// The seed report's DMP policy, one per planar degree of freedom d in {x, y, theta}:
//
//   a_d = -K (s_d - g_d) - D v_d + b_d(t)^T (theta_d + eps_t)      (eq. 4 and 8)
//   a_d = -K (s_d - g_d) - D v_d + b_d(t)^T theta_d + eps_t        (eq. 13)
//   z_t = exp(-alpha t dt),  alpha = -ln(z_T) / (T dt)              (eq. 5, z_0 = 1)
//   psi_j = exp(-h_j (z_t - c_j)^2)                                 (eq. 7)
//   [b_d]_j = psi_j / sum_i psi_i * z_t * |s0_d - g_d|              (eq. 6)
//
// z_T (final_phase) defaults to 0.01, so the forcing has decayed to 1% at the horizon.
// When sum_i psi_i underflows to 0 the basis is taken as 0 (the 0/0 guard).
// With every theta at 0 and no exploration, the DMP is the PD controller.

#include <array>
#include <vector>

#include "peglab/core/policy.hpp"

namespace peglab {

enum class Exploration {
  none,       ///< deterministic
  parameter,  ///< eps_t ~ N(0, variance I_p) added to theta_d at every step (eq. 8, PI^2)
  /// eps_t ~ N(0, variance) added to each action (eq. 13-15, REINFORCE); the seed's
  /// eq. 56-57 write bᵀΣb instead, the parameter-space variance of eq. 10
  action,
};

struct DmpConfig {
  double stiffness = 1.0;             ///< K [N/m and N m/rad]
  double damping = 0.5;               ///< D [N s/m and N m s/rad]
  std::vector<double> centres{0.95};  ///< c_j in [0, 1], one per basis function
  std::vector<double> widths{2.0};    ///< h_j > 0, one per basis function
  /// theta_d for d = x, y, theta, each of size p = centres.size()
  std::array<std::vector<double>, kDofCount> weights{
      std::vector<double>{0.0}, std::vector<double>{0.0}, std::vector<double>{0.0}};
  double final_phase = 0.01;  ///< z at the horizon, in (0, 1)
  Exploration exploration = Exploration::none;
  double variance = 0.001;  ///< Sigma = variance * I (per DOF), for the exploration modes
  /// The DOFs that get exploration noise. Learning sets this to the learned DOFs, so a
  /// DOF that is not learned runs its deterministic DMP (the seed's eq. 55 keeps F_x a
  /// plain PD while theta_y and theta_theta are learned); its recorded noise is 0.
  std::array<bool, kDofCount> explored{true, true, true};
};

/// Sets the bases (one width per centre) and gives every DOF one weight per basis, each
/// the DOF's first weight: the normalised activations sum to 1, so the initial forcing is
/// the same as with one basis of that weight.
void set_bases(DmpConfig& config, std::vector<double> centres, std::vector<double> widths);

/// p >= 2 basis functions spread evenly in time over the episode: c_j = z_T^(j / (p - 1)),
/// the phase at t_j = j T / (p - 1), from 1 down to final_phase; h_j = 4 ln 2 / d_j^2 with
/// d_j the distance to the next centre (the previous one for the last), so that
/// neighbouring basis functions cross at half height. Sets them with set_bases.
void spread_bases(DmpConfig& config, int p);

class DmpPolicy final : public Policy {
 public:
  explicit DmpPolicy(DmpConfig config);  // throws InputError on inconsistent sizes

  void begin_episode(const EpisodeSpec& episode) override;
  Action act(int step, const State& s, RandomStream& rng, double* record) override;
  /// Per step and DOF d: the noise (p numbers for parameter exploration, 1 for action
  /// exploration, none without exploration), then the basis b_d (p numbers).
  int record_width() const override;
  std::vector<std::string> record_fields() const override;

  int basis_count() const { return static_cast<int>(config_.centres.size()); }
  const DmpConfig& config() const { return config_; }
  void set_weights(Dof dof, const std::vector<double>& weights);
  /// Canonical phase z at control step t of the current episode.
  double phase(int step) const;
  /// b_d at control step t of the current episode (p numbers).
  const double* basis(Dof dof, int step) const;
  /// The normalised activations psi_j / sum psi at phase z (the guard gives 0s).
  static void normalised_activations(const DmpConfig& config, double z, double* out);

 private:
  int noise_width() const;
  DmpConfig config_;
  double alpha_ = 0.0;
  double dt_ = 0.0;
  int horizon_ = 0;
  State goal_ = State::Zero();
  std::vector<double> basis_;  // horizon x 3 x p, filled by begin_episode
};

/// PD controller a = -K (s - g) - D v on every DOF (the DMP with all theta = 0).
class PdPolicy final : public Policy {
 public:
  PdPolicy(double stiffness, double damping) : stiffness_(stiffness), damping_(damping) {}
  void begin_episode(const EpisodeSpec& episode) override { goal_ = episode.goal; }
  Action act(int step, const State& s, RandomStream& rng, double* record) override;

 private:
  double stiffness_;
  double damping_;
  State goal_ = State::Zero();
};

}  // namespace peglab
