#include <cmath>
#include <utility>

#include "peglab/core/errors.hpp"
#include "peglab/policies/dmp.hpp"

namespace peglab {

DmpPolicy::DmpPolicy(DmpConfig config) : config_(std::move(config)) {
  const std::size_t p = config_.centres.size();
  if (p == 0) throw InputError("dmp: at least one basis function is needed");
  if (config_.widths.size() != p) throw InputError("dmp: one width per centre is needed");
  for (std::size_t j = 0; j < p; ++j) {
    if (!(config_.widths[j] > 0.0)) throw InputError("dmp: widths h_j must be > 0");
  }
  for (const auto& w : config_.weights) {
    if (w.size() != p) throw InputError("dmp: each DOF needs one weight per basis function");
  }
  if (!(config_.final_phase > 0.0 && config_.final_phase < 1.0)) {
    throw InputError("dmp: final_phase must be in (0, 1)");
  }
  if (config_.exploration != Exploration::none && !(config_.variance >= 0.0)) {
    throw InputError("dmp: exploration variance must be >= 0");
  }
}

void set_bases(DmpConfig& config, std::vector<double> centres, std::vector<double> widths) {
  if (centres.empty() || widths.size() != centres.size()) {
    throw InputError("dmp: one width per centre, and at least one, is needed");
  }
  for (auto& w : config.weights) w.assign(centres.size(), w.empty() ? 0.0 : w.front());
  config.centres = std::move(centres);
  config.widths = std::move(widths);
}

void spread_bases(DmpConfig& config, int p) {
  if (p < 2) throw InputError("dmp: spread_bases needs p >= 2 basis functions");
  if (!(config.final_phase > 0.0 && config.final_phase < 1.0)) {
    throw InputError("dmp: final_phase must be in (0, 1)");
  }
  const auto n = static_cast<std::size_t>(p);
  std::vector<double> centres(n), widths(n);
  for (std::size_t j = 0; j < n; ++j) {
    centres[j] = std::pow(config.final_phase, static_cast<double>(j) / (p - 1));
  }
  for (std::size_t j = 0; j < n; ++j) {
    const double d = centres[j] - centres[j + 1 < n ? j + 1 : j - 1];
    widths[j] = 4.0 * std::log(2.0) / (d * d);
  }
  set_bases(config, std::move(centres), std::move(widths));
}

void DmpPolicy::set_weights(Dof dof, const std::vector<double>& weights) {
  if (weights.size() != config_.centres.size()) {
    throw InputError("dmp: each DOF needs one weight per basis function");
  }
  config_.weights[static_cast<std::size_t>(dof)] = weights;
}

void DmpPolicy::normalised_activations(const DmpConfig& config, double z, double* out) {
  const std::size_t p = config.centres.size();
  double sum = 0.0;
  for (std::size_t j = 0; j < p; ++j) {
    const double d = z - config.centres[j];
    out[j] = std::exp(-config.widths[j] * d * d);
    sum += out[j];
  }
  const double scale = sum > 0.0 ? 1.0 / sum : 0.0;  // 0/0 guard: no activation at all
  for (std::size_t j = 0; j < p; ++j) out[j] *= scale;
}

double DmpPolicy::phase(int step) const { return std::exp(-alpha_ * step * dt_); }

void DmpPolicy::begin_episode(const EpisodeSpec& episode) {
  const std::size_t p = config_.centres.size();
  dt_ = episode.control_period;
  horizon_ = episode.horizon;
  goal_ = episode.goal;
  alpha_ = -std::log(config_.final_phase) / (horizon_ * dt_);
  basis_.resize(static_cast<std::size_t>(horizon_) * kDofCount * p);
  for (int t = 0; t < horizon_; ++t) {
    const double z = phase(t);
    for (int d = 0; d < kDofCount; ++d) {
      double* b = basis_.data() + (static_cast<std::size_t>(t) * kDofCount + d) * p;
      normalised_activations(config_, z, b);
      const double scale = z * std::abs(episode.initial_state[d] - goal_[d]);
      for (std::size_t j = 0; j < p; ++j) b[j] *= scale;
    }
  }
}

const double* DmpPolicy::basis(Dof dof, int step) const {
  const std::size_t p = config_.centres.size();
  return basis_.data() + (static_cast<std::size_t>(step) * kDofCount + static_cast<int>(dof)) * p;
}

int DmpPolicy::noise_width() const {
  switch (config_.exploration) {
    case Exploration::parameter:
      return basis_count();
    case Exploration::action:
      return 1;
    case Exploration::none:
      break;
  }
  return 0;
}

int DmpPolicy::record_width() const {
  if (config_.exploration == Exploration::none) return 0;
  return kDofCount * (noise_width() + basis_count());
}

std::vector<std::string> DmpPolicy::record_fields() const {
  std::vector<std::string> fields;
  if (config_.exploration == Exploration::none) return fields;
  static const char* names[kDofCount] = {"x", "y", "theta"};
  for (int d = 0; d < kDofCount; ++d) {
    for (int j = 0; j < noise_width(); ++j)
      fields.push_back("eps_" + std::string(names[d]) + "_" + std::to_string(j));
    for (int j = 0; j < basis_count(); ++j)
      fields.push_back("b_" + std::string(names[d]) + "_" + std::to_string(j));
  }
  return fields;
}

Action DmpPolicy::act(int step, const State& s, RandomStream& rng, double* record) {
  const int p = basis_count();
  const int t = step < horizon_ ? step : horizon_ - 1;
  const double sigma = std::sqrt(config_.variance);
  Action a;
  for (int d = 0; d < kDofCount; ++d) {
    const double* b = basis(static_cast<Dof>(d), t);
    const std::vector<double>& theta = config_.weights[static_cast<std::size_t>(d)];
    double forcing = 0.0;
    double action_noise = 0.0;
    double* noise_out = record != nullptr ? record + d * (noise_width() + p) : nullptr;
    const Exploration exploration =
        config_.explored[static_cast<std::size_t>(d)] ? config_.exploration : Exploration::none;
    if (noise_out) {
      for (int j = 0; j < noise_width(); ++j) noise_out[j] = 0.0;
    }
    switch (exploration) {
      case Exploration::none:
        for (int j = 0; j < p; ++j) forcing += b[j] * theta[static_cast<std::size_t>(j)];
        break;
      case Exploration::parameter:
        for (int j = 0; j < p; ++j) {
          const double eps = sigma * rng.normal();
          if (noise_out) noise_out[j] = eps;
          forcing += b[j] * (theta[static_cast<std::size_t>(j)] + eps);
        }
        break;
      case Exploration::action:
        for (int j = 0; j < p; ++j) forcing += b[j] * theta[static_cast<std::size_t>(j)];
        action_noise = sigma * rng.normal();
        if (noise_out) noise_out[0] = action_noise;
        break;
    }
    if (noise_out) {
      for (int j = 0; j < p; ++j) noise_out[noise_width() + j] = b[j];
    }
    a[d] = -config_.stiffness * (s[d] - goal_[d]) - config_.damping * s[d + 3] + forcing +
           action_noise;
  }
  return a;
}

Action PdPolicy::act(int, const State& s, RandomStream&, double*) {
  Action a;
  for (int d = 0; d < kDofCount; ++d) {
    a[d] = -stiffness_ * (s[d] - goal_[d]) - damping_ * s[d + 3];
  }
  return a;
}

}  // namespace peglab
