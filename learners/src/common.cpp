#include "common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "peglab/core/errors.hpp"

namespace peglab {

bool usable(const RolloutSample& sample) { return !sample.diverged && std::isfinite(sample.cost); }

namespace detail {

void check_parameters(std::string_view learner, const Eigen::VectorXd& theta,
                      Eigen::Index expected_size) {
  if (theta.size() == 0) throw InputError(fmt::format("learner '{}': theta is empty", learner));
  if (expected_size >= 0 && theta.size() != expected_size) {
    throw InputError(fmt::format("learner '{}': expected {} parameters, got {}", learner,
                                 expected_size, theta.size()));
  }
  if (!theta.allFinite()) {
    throw InputError(fmt::format("learner '{}': parameters must be finite", learner));
  }
}

void check_batch_size(std::string_view learner, std::size_t got, std::size_t expected) {
  if (got != expected) {
    throw RunError(
        fmt::format("learner '{}': tell() got {} samples, ask() gave {}", learner, got, expected));
  }
}

bool summarise_kept(UpdateInfo& info, std::size_t kept, std::size_t batch, double cost_sum) {
  info.used = static_cast<int>(kept);
  if (info.excluded > 0) {
    add_message(info, fmt::format("{} of {} samples diverged or were not finite and were left out",
                                  info.excluded, batch));
  }
  if (kept == 0) {
    add_message(info, "no sample left; no update");
    return false;
  }
  info.mean_cost = cost_sum / static_cast<double>(kept);
  return true;
}

std::vector<Eigen::VectorXd> standard_normal_batch(const StreamKey& key, int iteration, int count,
                                                   Eigen::Index n) {
  StreamKey k = key;
  k.iteration += static_cast<std::uint64_t>(iteration);
  RandomStream rng(k);
  std::vector<Eigen::VectorXd> z(static_cast<std::size_t>(count), Eigen::VectorXd(n));
  for (Eigen::VectorXd& v : z) {
    for (Eigen::Index i = 0; i < n; ++i) v[i] = rng.normal();
  }
  return z;
}

std::vector<Eigen::Index> rank_by_cost(const Eigen::VectorXd& costs) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(costs.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return costs[a] < costs[b]; });
  return order;
}

void add_message(UpdateInfo& info, const std::string& sentence) {
  if (!info.message.empty()) info.message += "; ";
  info.message += sentence;
}

Eigen::VectorXd bounded_step(const Eigen::VectorXd& step, double max_step, UpdateInfo& info) {
  const double norm = step.norm();
  if (!(max_step > 0.0) || !(norm > max_step)) return step;
  add_message(info,
              fmt::format("step of length {:.6g} shortened to max_step {:.6g}", norm, max_step));
  return step * (max_step / norm);
}

void check_max_step(std::string_view learner, double max_step) {
  if (!(std::isfinite(max_step) && max_step >= 0.0)) {
    throw InputError(fmt::format("learner '{}': max_step must be finite and >= 0", learner));
  }
}

void apply_update(Eigen::VectorXd& theta, const Eigen::VectorXd& update, UpdateInfo& info) {
  info.update = Eigen::VectorXd::Zero(theta.size());
  info.updated = false;
  if (!update.allFinite()) {
    add_message(info, "the update is not finite (overflow?); theta is unchanged");
    return;
  }
  const Eigen::VectorXd next = theta + update;
  if (!next.allFinite()) {
    add_message(info, "theta + update is not finite; theta is unchanged");
    return;
  }
  info.update = next - theta;
  info.updated = true;
  theta = next;
}

}  // namespace detail
}  // namespace peglab
