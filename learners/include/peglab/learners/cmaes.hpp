#pragma once
// CMA-ES, as N. Hansen, "The CMA Evolution Strategy: A Tutorial" (arXiv:1604.00772, 2016)
// gives it in its Appendix A and Table 1: default population, recombination weights
// (the negative ones of active CMA included), evolution paths, rank-one and rank-mu
// updates, cumulative step-size adaptation. Symbols as in the tutorial:
//
//   sample   z_k ~ N(0, I) (the learner's stream: detail::standard_normal_batch),
//            y_k = B D z_k, x_k = m + sigma y_k,           k = 1..lambda
//   rank     by cost; y_{i:lambda} the i-th best
//   mean     <y>_w = sum_{i<=mu} w_i y_{i:lambda},  m' = m + c_m sigma <y>_w
//   paths    p_sigma' = (1 - c_sigma) p_sigma + sqrt(c_sigma (2 - c_sigma) mu_eff) C^{-1/2} <y>_w
//            h_sigma = [ |p_sigma'| / sqrt(1 - (1 - c_sigma)^(2 (g + 1))) < (1.4 + 2/(n + 1))
//            E|N(0,I)| ] p_c' = (1 - c_c) p_c + h_sigma sqrt(c_c (2 - c_c) mu_eff) <y>_w
//   C        w°_i = w_i (w_i >= 0) or w_i n / |C^{-1/2} y_{i:lambda}|^2 (w_i < 0)
//            C' = (1 + c_1 delta(h_sigma) - c_1 - c_mu sum_j w_j) C + c_1 p_c' p_c'^T
//                 + c_mu sum_i w°_i y_{i:lambda} y_{i:lambda}^T,  delta = (1 - h_sigma) c_c (2 -
//                 c_c)
//   sigma    sigma' = sigma exp((c_sigma / d_sigma) (|p_sigma'| / E|N(0,I)| - 1))
//
// with lambda = 4 + floor(3 ln n), mu = floor(lambda / 2), w'_i = ln((lambda + 1)/2) - ln i,
// and c_sigma, d_sigma, c_c, c_1, c_mu, c_m = 1 and the scaling of the negative weights as
// in Table 1 (cmaes.cpp). Rollouts run without exploration noise: only their costs are read.
//
// Divergence: a diverged sample (or one with a non-finite cost) ranks after every usable
// one (worst first among themselves by index); with fewer than mu usable samples there is
// no update, since the mean would move towards diverged samples.

#include "peglab/learners/learner.hpp"

namespace peglab {

struct CmaesConfig {
  int population = 0;  ///< lambda; 0: the default 4 + floor(3 ln n)
  /// sigma_0, the initial step size (C_0 = I). 0.3 by measurement on the seed's DMP
  /// problem (Box2D, seeds 1-10, 200 iterations): sigma_0 0.1 and 0.3 learn on 1 of 10 (seed
  /// 5, 18 rollouts), 1.0 on none; the other runs end on the jammed plateau (cost 1.034e5)
  double sigma = 0.3;
};

/// The strategy parameters of Table 1 for dimension n and population lambda.
struct CmaesParameters {
  int n = 0, lambda = 0, mu = 0;
  Eigen::VectorXd weights;  ///< w_1..w_lambda (w_i < 0 for i > mu), sum_{i<=mu} w_i = 1
  double mu_eff = 0.0, c_sigma = 0.0, d_sigma = 0.0, c_c = 0.0, c_1 = 0.0, c_mu = 0.0;
  double c_m = 1.0;
  double chi_n = 0.0;  ///< E|N(0, I)| ~ sqrt(n) (1 - 1/(4n) + 1/(21 n^2))

  /// lambda <= 0: the default population.
  static CmaesParameters defaults(int n, int lambda = 0);
};

class Cmaes final : public Learner {
 public:
  /// Throws InputError on an empty or non-finite initial, sigma <= 0, population < 2.
  Cmaes(Eigen::VectorXd initial, CmaesConfig config, StreamKey key = {});

  std::vector<Eigen::VectorXd> ask() override;
  UpdateInfo tell(const std::vector<RolloutSample>& batch) override;
  const Eigen::VectorXd& parameters() const override { return mean_; }
  /// Moves the mean; the step size, covariance and paths are kept.
  void set_parameters(const Eigen::VectorXd& theta) override;
  int iteration() const override { return iteration_; }
  std::string_view name() const override { return "cmaes"; }

  const CmaesParameters& strategy() const { return p_; }
  double sigma() const { return sigma_; }
  const Eigen::MatrixXd& covariance() const { return c_; }

 private:
  Eigen::MatrixXd rank_mu_update(const Eigen::MatrixXd& y, const Eigen::MatrixXd& c_inv_sqrt) const;
  CmaesParameters p_;
  Eigen::VectorXd mean_;
  double sigma_;
  Eigen::MatrixXd c_;        // C
  Eigen::MatrixXd b_;        // B: eigenvectors of C
  Eigen::VectorXd d_;        // D: square roots of C's eigenvalues
  Eigen::VectorXd p_sigma_;  // conjugate evolution path
  Eigen::VectorXd p_c_;      // evolution path
  StreamKey key_;
  int iteration_ = 0;
  int sampled_for_ = -1;
  std::vector<Eigen::VectorXd> samples_;
};

}  // namespace peglab
