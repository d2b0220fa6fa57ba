#pragma once
// Finite Differences (seed eq. 22-24).
//
// Each iteration perturbs theta by N >= l vectors delta_i (the rows of DeltaTheta, N x l,
// l = the number of parameters) and estimates, with `rollouts_per_estimate` rollouts
// each, J-hat(theta + delta_i) and J-hat(theta - delta_i) (J-hat averages their costs).
// With DeltaJ_i = J-hat(theta + delta_i) - J-hat(theta - delta_i) ~= 2 delta_i^T g, the
// gradient g is the least-squares solution of
//
//   (2 DeltaTheta) g = DeltaJ,
//
// i.e. eq. 24 g = (D^T D)^-1 D^T DeltaJ with D = 2 DeltaTheta; eq. 23 writes D itself,
// with 2 delta on its diagonal. It is solved by a complete orthogonal decomposition, never
// an explicit inverse (it also gives the minimum-norm solution when rows were dropped,
// see below). Update (eq. 21): theta <- theta - eta g.
//
// Perturbations:
//   axis   (default): delta_i = delta e_(i mod l), i = 0..N-1 (N = l unless set: N > l
//          repeats the axes);
//   sphere: N vectors uniform on the sphere of radius delta, drawn from the learner's own
//          stream RandomStream({key.seed, key.run, key.iteration + iteration, key.rollout}),
//          so they depend only on the key and the iteration.
//
// Batch order (ask() and tell()): index (2 i + side) m + r, for perturbation i, side 0
// (theta + delta_i) or 1 (theta - delta_i), repetition r < m = rollouts_per_estimate.
//
// Divergence: an estimate any of whose m rollouts diverged (or has a non-finite cost) is
// given the penalty cost instead of its mean: `divergence_penalty` when > 0, otherwise the
// largest J-hat of the batch's clean estimates (so a diverging side never looks better
// than the worst side seen). A perturbation whose two sides are both penalised carries no
// information and its row is dropped. If no estimate is clean, there is no update.

#include "peglab/learners/learner.hpp"

namespace peglab {

enum class Perturbation {
  axis,    ///< +-delta e_i, one parameter at a time (eq. 23)
  sphere,  ///< uniform directions on the sphere of radius delta
};

struct FiniteDifferencesConfig {
  double learning_rate = 1e-8;  ///< eta (Table 1: 1e-8 for the DMP, Table 2: 1e-5 linear)
  double delta = 1.0;           ///< perturbation size (Table 1)
  int rollouts_per_estimate = 1;
  Perturbation perturbation = Perturbation::axis;
  int perturbation_count = 0;       ///< N, >= l; 0 means N = l
  double divergence_penalty = 0.0;  ///< > 0: fixed J-hat for a diverged estimate; 0: see above
  /// > 0: an update longer than this (Euclidean norm) is shortened to it, its direction
  /// kept (not in the seed); 0: eq. 21 as written
  double max_step = 0.0;
};

class FiniteDifferences final : public Learner {
 public:
  /// Throws InputError on an empty or non-finite initial, a non-positive delta or
  /// rollouts_per_estimate, or 0 < perturbation_count < l.
  FiniteDifferences(Eigen::VectorXd initial, FiniteDifferencesConfig config, StreamKey key = {});

  std::vector<Eigen::VectorXd> ask() override;
  UpdateInfo tell(const std::vector<RolloutSample>& batch) override;
  const Eigen::VectorXd& parameters() const override { return theta_; }
  void set_parameters(const Eigen::VectorXd& theta) override;
  int iteration() const override { return iteration_; }
  std::string_view name() const override { return "fd"; }

  /// N (rows of DeltaTheta).
  int perturbation_count() const { return count_; }
  /// 2 N m rollouts per iteration.
  int batch_size() const { return 2 * count_ * config_.rollouts_per_estimate; }
  /// DeltaTheta of the current iteration: N x l, row i = delta_i.
  const Eigen::MatrixXd& perturbations();
  const FiniteDifferencesConfig& config() const { return config_; }

  /// The least-squares g of (2 perturbations) g = delta_j (eq. 24).
  static Eigen::VectorXd solve_gradient(const Eigen::MatrixXd& perturbations,
                                        const Eigen::VectorXd& delta_j);

 private:
  Eigen::VectorXd theta_;
  FiniteDifferencesConfig config_;
  StreamKey key_;
  int count_ = 0;
  int iteration_ = 0;
  int perturbed_for_ = -1;  // iteration that perturbations_ belong to
  Eigen::MatrixXd perturbations_;
};

}  // namespace peglab
