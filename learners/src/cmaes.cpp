#include "peglab/learners/cmaes.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common.hpp"
#include "peglab/core/errors.hpp"

namespace peglab {

CmaesParameters CmaesParameters::defaults(int n, int lambda) {
  CmaesParameters p;
  p.n = n;
  const double dn = n;
  p.lambda = lambda > 0 ? lambda : 4 + static_cast<int>(std::floor(3.0 * std::log(dn)));
  p.mu = p.lambda / 2;
  Eigen::VectorXd w(p.lambda);  // w'_i, i = 1..lambda
  for (int i = 0; i < p.lambda; ++i) {
    w[i] = std::log((p.lambda + 1) / 2.0) - std::log(i + 1.0);
  }
  const Eigen::VectorXd positive = w.head(p.mu);
  const Eigen::VectorXd negative = w.tail(p.lambda - p.mu);
  p.mu_eff = positive.sum() * positive.sum() / positive.squaredNorm();
  const double mu_eff_minus = negative.size() > 0 && negative.squaredNorm() > 0.0
                                  ? negative.sum() * negative.sum() / negative.squaredNorm()
                                  : 0.0;

  // Table 1
  const double alpha_cov = 2.0;
  p.c_sigma = (p.mu_eff + 2.0) / (dn + p.mu_eff + 5.0);
  p.d_sigma = 1.0 + 2.0 * std::max(0.0, std::sqrt((p.mu_eff - 1.0) / (dn + 1.0)) - 1.0) + p.c_sigma;
  p.c_c = (4.0 + p.mu_eff / dn) / (dn + 4.0 + 2.0 * p.mu_eff / dn);
  p.c_1 = alpha_cov / ((dn + 1.3) * (dn + 1.3) + p.mu_eff);
  p.c_mu = std::min(1.0 - p.c_1, alpha_cov * (p.mu_eff - 2.0 + 1.0 / p.mu_eff) /
                                     ((dn + 2.0) * (dn + 2.0) + alpha_cov * p.mu_eff / 2.0));
  p.c_m = 1.0;
  p.chi_n = std::sqrt(dn) * (1.0 - 1.0 / (4.0 * dn) + 1.0 / (21.0 * dn * dn));

  // positive weights sum to 1; negative ones scaled by min(alpha_mu^-, alpha_mueff^-,
  // alpha_posdef^-) over the sum of their magnitudes
  p.weights = Eigen::VectorXd(p.lambda);
  const double positive_sum = positive.sum();
  const double negative_sum = -negative.sum();
  double scale = 0.0;
  if (negative_sum > 0.0) {
    const double alpha_mu =
        p.c_mu > 0.0 ? 1.0 + p.c_1 / p.c_mu : std::numeric_limits<double>::infinity();
    const double alpha_mu_eff = 1.0 + 2.0 * mu_eff_minus / (p.mu_eff + 2.0);
    const double alpha_posdef = p.c_mu > 0.0 ? (1.0 - p.c_1 - p.c_mu) / (dn * p.c_mu)
                                             : std::numeric_limits<double>::infinity();
    scale = std::min({alpha_mu, alpha_mu_eff, alpha_posdef}) / negative_sum;
  }
  for (int i = 0; i < p.lambda; ++i) {
    p.weights[i] = w[i] >= 0.0 ? w[i] / positive_sum : scale * w[i];
  }
  return p;
}

Cmaes::Cmaes(Eigen::VectorXd initial, CmaesConfig config, StreamKey key)
    : mean_(std::move(initial)), sigma_(config.sigma), key_(key) {
  detail::check_parameters("cmaes", mean_);
  if (!(config.sigma > 0.0) || !std::isfinite(config.sigma)) {
    throw InputError("learner 'cmaes': sigma must be finite and > 0");
  }
  if (config.population != 0 && config.population < 2) {
    throw InputError("learner 'cmaes': population must be >= 2 (or 0 for the default)");
  }
  const auto n = mean_.size();
  p_ = CmaesParameters::defaults(static_cast<int>(n), config.population);
  c_ = Eigen::MatrixXd::Identity(n, n);
  b_ = Eigen::MatrixXd::Identity(n, n);
  d_ = Eigen::VectorXd::Ones(n);
  p_sigma_ = Eigen::VectorXd::Zero(n);
  p_c_ = Eigen::VectorXd::Zero(n);
}

void Cmaes::set_parameters(const Eigen::VectorXd& theta) {
  detail::check_parameters("cmaes", theta, mean_.size());
  mean_ = theta;
  sampled_for_ = -1;
}

std::vector<Eigen::VectorXd> Cmaes::ask() {
  if (sampled_for_ == iteration_) return samples_;  // the same batch until tell()
  const std::vector<Eigen::VectorXd> z =
      detail::standard_normal_batch(key_, iteration_, p_.lambda, mean_.size());
  samples_.clear();
  for (const Eigen::VectorXd& zk : z) {
    samples_.push_back(mean_ + sigma_ * (b_ * d_.cwiseProduct(zk)));
  }
  sampled_for_ = iteration_;
  return samples_;
}

// The rank-mu term sum_i w_i y_i y_i^T, a negative weight (active CMA) scaled by n over the
// squared Mahalanobis length of its y_i
Eigen::MatrixXd Cmaes::rank_mu_update(const Eigen::MatrixXd& y,
                                      const Eigen::MatrixXd& c_inv_sqrt) const {
  const Eigen::Index n = mean_.size();
  Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < p_.lambda; ++i) {
    double w = p_.weights[i];
    if (w < 0.0) {
      const double norm2 = (c_inv_sqrt * y.col(i)).squaredNorm();
      w = norm2 > 0.0 ? w * n / norm2 : 0.0;
    }
    rank_mu += w * y.col(i) * y.col(i).transpose();
  }
  return rank_mu;
}

UpdateInfo Cmaes::tell(const std::vector<RolloutSample>& batch) {
  detail::check_batch_size("cmaes", batch.size(), static_cast<std::size_t>(p_.lambda));
  const std::vector<Eigen::VectorXd> xs = ask();  // the samples these results are of
  UpdateInfo info;
  info.update = Eigen::VectorXd::Zero(mean_.size());
  // unusable samples rank last: +infinity, ties by index
  Eigen::VectorXd costs(p_.lambda);
  std::size_t kept = 0;
  double cost_sum = 0.0;
  for (int k = 0; k < p_.lambda; ++k) {
    const RolloutSample& s = batch[static_cast<std::size_t>(k)];
    costs[k] = usable(s) ? s.cost : std::numeric_limits<double>::infinity();
    if (usable(s)) {
      cost_sum += s.cost;
      ++kept;
    }
  }
  info.excluded = p_.lambda - static_cast<int>(kept);
  const int generation = iteration_;
  ++iteration_;
  if (!detail::summarise_kept(info, kept, batch.size(), cost_sum)) return info;
  if (kept < static_cast<std::size_t>(p_.mu)) {
    detail::add_message(
        info, fmt::format("only {} usable samples, fewer than mu = {}; no update", kept, p_.mu));
    return info;
  }
  const std::vector<Eigen::Index> order = detail::rank_by_cost(costs);
  const Eigen::Index n = mean_.size();
  Eigen::MatrixXd y(n, p_.lambda);  // y_{i:lambda}, best first
  for (int i = 0; i < p_.lambda; ++i) {
    y.col(i) = (xs[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] - mean_) / sigma_;
  }
  const Eigen::VectorXd y_w = y.leftCols(p_.mu) * p_.weights.head(p_.mu);
  const Eigen::MatrixXd c_inv_sqrt = b_ * d_.cwiseInverse().asDiagonal() * b_.transpose();

  const Eigen::VectorXd step = p_.c_m * sigma_ * y_w;
  Eigen::VectorXd p_sigma =
      (1.0 - p_.c_sigma) * p_sigma_ +
      std::sqrt(p_.c_sigma * (2.0 - p_.c_sigma) * p_.mu_eff) * (c_inv_sqrt * y_w);
  const double p_sigma_norm = p_sigma.norm();
  const double h_threshold = (1.4 + 2.0 / (n + 1.0)) * p_.chi_n;
  const double h_sigma =
      p_sigma_norm / std::sqrt(1.0 - std::pow(1.0 - p_.c_sigma, 2.0 * (generation + 1))) <
              h_threshold
          ? 1.0
          : 0.0;
  Eigen::VectorXd p_c =
      (1.0 - p_.c_c) * p_c_ + h_sigma * std::sqrt(p_.c_c * (2.0 - p_.c_c) * p_.mu_eff) * y_w;
  const Eigen::MatrixXd rank_mu = rank_mu_update(y, c_inv_sqrt);
  const double delta = (1.0 - h_sigma) * p_.c_c * (2.0 - p_.c_c);
  Eigen::MatrixXd c = (1.0 + p_.c_1 * delta - p_.c_1 - p_.c_mu * p_.weights.sum()) * c_ +
                      p_.c_1 * p_c * p_c.transpose() + p_.c_mu * rank_mu;
  c = 0.5 * (c + c.transpose());
  const double sigma =
      sigma_ * std::exp((p_.c_sigma / p_.d_sigma) * (p_sigma_norm / p_.chi_n - 1.0));

  // nothing non-finite may enter the state: a refused update keeps all of it
  detail::apply_update(mean_, step, info);
  if (!info.updated) return info;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c);
  if (!c.allFinite() || !std::isfinite(sigma) || eig.info() != Eigen::Success ||
      eig.eigenvalues().minCoeff() <= 0.0) {
    detail::add_message(info, "the adapted covariance or step size is not valid; kept");
    return info;
  }
  c_ = c;
  b_ = eig.eigenvectors();
  d_ = eig.eigenvalues().cwiseSqrt();
  p_sigma_ = p_sigma;
  p_c_ = p_c;
  sigma_ = sigma;
  return info;
}

}  // namespace peglab
