#pragma once
// REINFORCE (Williams 1992; seed eq. 25-32).
//
// Erratum 4 of the seed: eq. 25's first line drops the gradient; it is
// grad J = grad E[C(tau)] = E[C(tau) grad log p(tau)], and grad log p(tau) is the score
// sum_t grad_theta log pi(a_t|s_t) (eq. 28): the dynamics drop out. With K rollouts
// at theta (eq. 32),
//
//   g_h = (1/K) sum_k (C_k - b_h) score_{k,h},      theta <- theta - eta g
//
// (costs are minimised). Baselines b, estimated from the same batch:
//   none:          b = 0;
//   scalar:        the seed's eq. 31, b = E[C ||score||^2] / E[||score||^2];
//   per_component: the optimal baseline of Peters & Schaal (2008) for each component h,
//                  b_h = E[score_h^2 C] / E[score_h^2].
// A zero denominator means every score (component) in the batch is 0, so that gradient
// component is 0 whatever b is; b is then taken as 0.
//
// Divergence: diverged samples, and samples with a non-finite cost or score, are left
// out; K is the number kept. If none is kept, there is no update.

#include "peglab/learners/learner.hpp"

namespace peglab {

enum class Baseline {
  none,           ///< b = 0
  scalar,         ///< seed eq. 31
  per_component,  ///< Peters & Schaal (2008)
};

struct ReinforceConfig {
  double learning_rate = 1e-8;  ///< eta (Table 1: 1e-8 for the DMP, Table 2: 1e-5 linear)
  int batch_size = 5;           ///< K rollouts per update (Table 1, Fig. 5)
  Baseline baseline = Baseline::scalar;
  /// > 0: an update longer than this (Euclidean norm) is shortened to it, its direction
  /// kept (not in the seed; see experiments/seed_dmp.toml for why it is there); 0: eq. 32
  double max_step = 0.0;
};

class Reinforce final : public Learner {
 public:
  /// Throws InputError on an empty or non-finite initial or batch_size < 1.
  Reinforce(Eigen::VectorXd initial, ReinforceConfig config);

  std::vector<Eigen::VectorXd> ask() override;
  UpdateInfo tell(const std::vector<RolloutSample>& batch) override;
  const Eigen::VectorXd& parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& theta) override;
  int iteration() const override { return iteration_; }
  std::string_view name() const override { return "reinforce"; }
  const ReinforceConfig& config() const { return config_; }

  /// The baseline of each component (size n; all equal for the scalar baseline) for the
  /// given samples (all usable, scores of size n).
  static Eigen::VectorXd baseline(const std::vector<const RolloutSample*>& samples, Baseline kind);
  /// (1/K) sum_k (C_k - b) score_k over the given samples.
  static Eigen::VectorXd estimate_gradient(const std::vector<const RolloutSample*>& samples,
                                           Baseline kind);

 private:
  Eigen::VectorXd theta_;
  ReinforceConfig config_;
  int iteration_ = 0;
};

}  // namespace peglab
