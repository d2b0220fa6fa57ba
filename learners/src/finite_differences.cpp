#include "peglab/learners/finite_differences.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "common.hpp"
#include "peglab/core/errors.hpp"

namespace peglab {

FiniteDifferences::FiniteDifferences(Eigen::VectorXd initial, FiniteDifferencesConfig config,
                                     StreamKey key)
    : theta_(std::move(initial)), config_(config), key_(key) {
  detail::check_parameters("fd", theta_);
  const auto l = static_cast<int>(theta_.size());
  if (!(config_.delta > 0.0 && std::isfinite(config_.delta))) {
    throw InputError("learner 'fd': delta must be finite and > 0");
  }
  if (config_.rollouts_per_estimate < 1) {
    throw InputError("learner 'fd': rollouts_per_estimate must be >= 1");
  }
  if (!(config_.learning_rate >= 0.0 && std::isfinite(config_.learning_rate))) {
    throw InputError("learner 'fd': learning_rate must be finite and >= 0");
  }
  if (!(config_.divergence_penalty >= 0.0 && std::isfinite(config_.divergence_penalty))) {
    throw InputError("learner 'fd': divergence_penalty must be finite and >= 0");
  }
  detail::check_max_step("fd", config_.max_step);
  count_ = config_.perturbation_count == 0 ? l : config_.perturbation_count;
  if (count_ < l) {
    throw InputError(fmt::format(
        "learner 'fd': perturbation_count = {} must be >= the {} parameters (or 0 for {})",
        config_.perturbation_count, l, l));
  }
}

void FiniteDifferences::set_parameters(const Eigen::VectorXd& theta) {
  detail::check_parameters("fd", theta, theta_.size());
  theta_ = theta;
}

const Eigen::MatrixXd& FiniteDifferences::perturbations() {
  if (perturbed_for_ == iteration_) return perturbations_;
  const auto l = theta_.size();
  perturbations_ = Eigen::MatrixXd::Zero(count_, l);
  switch (config_.perturbation) {
    case Perturbation::axis:
      for (int i = 0; i < count_; ++i) perturbations_(i, i % l) = config_.delta;
      break;
    case Perturbation::sphere: {
      StreamKey k = key_;
      k.iteration += static_cast<std::uint64_t>(iteration_);
      RandomStream rng(k);
      for (int i = 0; i < count_; ++i) {
        // a standard normal vector has a uniform direction; redraw the (measure-zero) 0
        Eigen::VectorXd v(l);
        double norm = 0.0;
        while (!(norm > 0.0)) {
          for (Eigen::Index j = 0; j < l; ++j) v[j] = rng.normal();
          norm = v.norm();
        }
        perturbations_.row(i) = (config_.delta / norm) * v.transpose();
      }
      break;
    }
  }
  perturbed_for_ = iteration_;
  return perturbations_;
}

std::vector<Eigen::VectorXd> FiniteDifferences::ask() {
  const Eigen::MatrixXd& d = perturbations();
  const int m = config_.rollouts_per_estimate;
  std::vector<Eigen::VectorXd> batch;
  batch.reserve(static_cast<std::size_t>(batch_size()));
  for (int i = 0; i < count_; ++i) {
    for (int side = 0; side < 2; ++side) {
      const Eigen::VectorXd theta = side == 0 ? Eigen::VectorXd(theta_ + d.row(i).transpose())
                                              : Eigen::VectorXd(theta_ - d.row(i).transpose());
      for (int r = 0; r < m; ++r) batch.push_back(theta);
    }
  }
  return batch;
}

Eigen::VectorXd FiniteDifferences::solve_gradient(const Eigen::MatrixXd& perturbations,
                                                  const Eigen::VectorXd& delta_j) {
  // (2 DeltaTheta) g = DeltaJ in the least-squares sense; eq. 23's matrix is 2 DeltaTheta
  const Eigen::MatrixXd design = 2.0 * perturbations;
  return design.completeOrthogonalDecomposition().solve(delta_j);
}

UpdateInfo FiniteDifferences::tell(const std::vector<RolloutSample>& batch) {
  detail::check_batch_size("fd", batch.size(), static_cast<std::size_t>(batch_size()));
  const Eigen::MatrixXd d = perturbations();
  const int m = config_.rollouts_per_estimate;
  UpdateInfo info;

  // J-hat of each estimate (2 i + side); NaN marks an estimate with a diverged rollout
  const int estimates = 2 * count_;
  Eigen::VectorXd j_hat(estimates);
  double cost_sum = 0.0;
  int penalised = 0;
  for (int e = 0; e < estimates; ++e) {
    double sum = 0.0;
    bool clean = true;
    for (int r = 0; r < m; ++r) {
      const RolloutSample& s = batch[static_cast<std::size_t>(e * m + r)];
      if (usable(s)) {
        sum += s.cost;
        cost_sum += s.cost;
        ++info.used;
      } else {
        ++info.excluded;
        clean = false;
      }
    }
    j_hat[e] = clean ? sum / m : std::numeric_limits<double>::quiet_NaN();
    if (!clean) ++penalised;
  }
  if (info.used > 0) info.mean_cost = cost_sum / info.used;
  info.gradient = Eigen::VectorXd::Zero(theta_.size());
  info.update = Eigen::VectorXd::Zero(theta_.size());
  ++iteration_;

  if (penalised == estimates) {
    detail::add_message(info, "every estimate had a diverged rollout; no update");
    return info;
  }
  double penalty = config_.divergence_penalty;
  if (!(penalty > 0.0)) {
    penalty = -std::numeric_limits<double>::infinity();
    for (int e = 0; e < estimates; ++e) {
      if (!std::isnan(j_hat[e])) penalty = std::max(penalty, j_hat[e]);
    }
  }
  if (penalised > 0) {
    detail::add_message(info, fmt::format("{} of {} estimates had a diverged rollout and got "
                                          "the penalty cost {}",
                                          penalised, estimates, penalty));
  }

  // rows with at least one clean side
  std::vector<int> rows;
  for (int i = 0; i < count_; ++i) {
    if (!std::isnan(j_hat[2 * i]) || !std::isnan(j_hat[2 * i + 1])) rows.push_back(i);
  }
  if (static_cast<int>(rows.size()) < count_) {
    detail::add_message(info, fmt::format("{} perturbations diverged on both sides and were "
                                          "dropped",
                                          count_ - static_cast<int>(rows.size())));
  }
  Eigen::MatrixXd kept(static_cast<Eigen::Index>(rows.size()), theta_.size());
  Eigen::VectorXd delta_j(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const int i = rows[r];
    const double plus = std::isnan(j_hat[2 * i]) ? penalty : j_hat[2 * i];
    const double minus = std::isnan(j_hat[2 * i + 1]) ? penalty : j_hat[2 * i + 1];
    kept.row(static_cast<Eigen::Index>(r)) = d.row(i);
    delta_j[static_cast<Eigen::Index>(r)] = plus - minus;
  }
  const Eigen::VectorXd g = solve_gradient(kept, delta_j);
  if (!g.allFinite()) {
    detail::add_message(info, "the gradient estimate is not finite; theta is unchanged");
    return info;
  }
  info.gradient = g;
  detail::apply_update(
      theta_, detail::bounded_step(-config_.learning_rate * g, config_.max_step, info), info);
  return info;
}

}  // namespace peglab
