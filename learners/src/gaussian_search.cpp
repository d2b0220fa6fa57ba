#include "peglab/learners/gaussian_search.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "common.hpp"
#include "peglab/core/errors.hpp"

namespace peglab {

GaussianSearch::GaussianSearch(Eigen::VectorXd initial, GaussianSearchConfig config, StreamKey key)
    : mean_(std::move(initial)), config_(config), key_(key) {
  const std::string_view who = name();
  detail::check_parameters(who, mean_);
  const auto require = [&](bool ok, const char* what) {
    if (!ok) throw InputError(fmt::format("learner '{}': {}", who, what));
  };
  require(config_.batch_size >= 2, "batch_size must be >= 2");
  require(config_.h >= 0.0 && std::isfinite(config_.h), "h must be finite and >= 0");
  require(config_.weighting != SearchWeighting::cem ||
              (config_.elites >= 1 && config_.elites <= config_.batch_size),
          "elites must be in [1, batch_size]");
  require(config_.variance > 0.0 && std::isfinite(config_.variance),
          "variance must be finite and > 0");
  require(config_.decay > 0.0 && config_.decay <= 1.0, "decay must be in (0, 1]");
  require(config_.adaptation_rate > 0.0 && config_.adaptation_rate <= 1.0,
          "adaptation_rate must be in (0, 1]");
  require(config_.min_variance >= 0.0 && std::isfinite(config_.min_variance),
          "min_variance must be finite and >= 0");
  const auto n = mean_.size();
  sigma_ = config_.variance * Eigen::MatrixXd::Identity(n, n);
}

void GaussianSearch::set_parameters(const Eigen::VectorXd& theta) {
  detail::check_parameters(name(), theta, mean_.size());
  mean_ = theta;
  sampled_for_ = -1;
}

std::vector<Eigen::VectorXd> GaussianSearch::ask() {
  if (sampled_for_ == iteration_) return samples_;  // the same batch until tell()
  const Eigen::LLT<Eigen::MatrixXd> llt(sigma_);
  const Eigen::MatrixXd l = llt.matrixL();
  const std::vector<Eigen::VectorXd> z =
      detail::standard_normal_batch(key_, iteration_, config_.batch_size, mean_.size());
  samples_.assign(z.size(), mean_);
  for (std::size_t k = 0; k < z.size(); ++k) samples_[k] += l * z[k];
  sampled_for_ = iteration_;
  return samples_;
}

Eigen::VectorXd GaussianSearch::weights(const Eigen::VectorXd& costs,
                                        const GaussianSearchConfig& config) {
  const Eigen::Index k = costs.size();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(k);
  if (k == 0) return w;
  if (config.weighting == SearchWeighting::pi_bb) {
    const double lo = costs.minCoeff(), range = costs.maxCoeff() - lo;
    if (!(range > 0.0)) return Eigen::VectorXd::Constant(k, 1.0 / static_cast<double>(k));
    w = (-config.h * (costs.array() - lo) / range).exp().matrix();
    return w / w.sum();
  }
  // CEM: the e lowest costs share the weight (ties broken by index, so it is deterministic)
  const std::vector<Eigen::Index> order = detail::rank_by_cost(costs);
  const Eigen::Index e = std::min<Eigen::Index>(config.elites, k);
  for (Eigen::Index i = 0; i < e; ++i) w[order[static_cast<std::size_t>(i)]] = 1.0 / e;
  return w;
}

UpdateInfo GaussianSearch::tell(const std::vector<RolloutSample>& batch) {
  const std::string_view who = name();
  detail::check_batch_size(who, batch.size(), static_cast<std::size_t>(config_.batch_size));
  const std::vector<Eigen::VectorXd> thetas = ask();  // the samples these results are of
  UpdateInfo info;
  info.update = Eigen::VectorXd::Zero(mean_.size());
  std::vector<std::size_t> kept;
  double cost_sum = 0.0;
  for (std::size_t k = 0; k < batch.size(); ++k) {
    if (!usable(batch[k])) {
      ++info.excluded;
      continue;
    }
    kept.push_back(k);
    cost_sum += batch[k].cost;
  }
  ++iteration_;
  if (!detail::summarise_kept(info, kept.size(), batch.size(), cost_sum)) return info;
  Eigen::VectorXd costs(static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i)
    costs[static_cast<Eigen::Index>(i)] = batch[kept[i]].cost;
  GaussianSearchConfig c = config_;
  c.elites = std::min<int>(config_.elites, static_cast<int>(kept.size()));
  const Eigen::VectorXd w = weights(costs, c);

  Eigen::VectorXd next = Eigen::VectorXd::Zero(mean_.size());
  Eigen::MatrixXd spread = Eigen::MatrixXd::Zero(mean_.size(), mean_.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Eigen::VectorXd& theta = thetas[kept[i]];
    const double wi = w[static_cast<Eigen::Index>(i)];
    next += wi * theta;
    const Eigen::VectorXd d = theta - mean_;  // around the mean they were drawn from
    spread += wi * d * d.transpose();
  }
  detail::apply_update(mean_, next - mean_, info);
  if (!info.updated) return info;
  switch (config_.covariance) {
    case CovarianceUpdate::fixed:
      break;
    case CovarianceUpdate::decay:
      sigma_ *= config_.decay * config_.decay;
      break;
    case CovarianceUpdate::adapt: {
      Eigen::MatrixXd s =
          (1.0 - config_.adaptation_rate) * sigma_ + config_.adaptation_rate * spread;
      s.diagonal().array() += config_.min_variance;
      s = 0.5 * (s + s.transpose());
      if (s.allFinite() && Eigen::LLT<Eigen::MatrixXd>(s).info() == Eigen::Success) {
        sigma_ = s;
      } else {
        detail::add_message(info, "the adapted covariance is not positive definite; kept");
      }
      break;
    }
  }
  return info;
}

}  // namespace peglab
