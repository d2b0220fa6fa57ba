#include "peglab/policies/linear_gaussian.hpp"

#include <cmath>
#include <numbers>

#include "peglab/core/errors.hpp"

namespace peglab {

LinearGaussianPolicy::LinearGaussianPolicy(LinearGaussianConfig config) {
  if (config.gains) {
    gains_ = *config.gains;
  } else {
    gains_.setZero();
    for (int d = 0; d < kDofCount; ++d) {
      gains_(d, d) = -config.stiffness;
      gains_(d, d + 3) = -config.damping;
    }
  }
  if (!gains_.allFinite()) throw InputError("linear_gaussian: the gains Theta must be finite");
  for (int d = 0; d < kDofCount; ++d) {
    if (!(std::isfinite(config.variance[d]) && config.variance[d] >= 0.0)) {
      throw InputError("linear_gaussian: each variance must be finite and >= 0");
    }
  }
  variance_ = config.variance;
  sigma_ = variance_.cwiseSqrt();
}

Action LinearGaussianPolicy::act(int, const State& s, RandomStream& rng, double* record) {
  const State feature = s - goal_;
  Action eps;
  // draw all three (even with a zero variance), so the stream's use does not depend on Sigma
  for (int d = 0; d < kDofCount; ++d) eps[d] = sigma_[d] * rng.normal();
  if (record != nullptr) {
    for (int d = 0; d < kDofCount; ++d) record[d] = eps[d];
    for (int i = 0; i < 6; ++i) record[3 + i] = feature[i];
  }
  return gains_ * feature + eps;
}

std::vector<std::string> LinearGaussianPolicy::record_fields() const {
  return {"eps_fx", "eps_fy", "eps_torque", "e_x", "e_y", "e_theta", "e_vx", "e_vy", "e_omega"};
}

Eigen::VectorXd LinearGaussianPolicy::parameters() const {
  Eigen::VectorXd theta(kParameterCount);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 6; ++c) theta[6 * r + c] = gains_(r, c);
  }
  return theta;
}

void LinearGaussianPolicy::set_parameters(const Eigen::VectorXd& theta) {
  if (theta.size() != kParameterCount) {
    throw InputError("linear_gaussian: expected 18 parameters (Theta row-major), got " +
                     std::to_string(theta.size()));
  }
  if (!theta.allFinite()) throw InputError("linear_gaussian: parameters must be finite");
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 6; ++c) gains_(r, c) = theta[6 * r + c];
  }
}

double LinearGaussianPolicy::log_density(const Action& a, const State& s) const {
  const Action eps = a - gains_ * (s - goal_);
  double log_p = 0.0;
  for (int d = 0; d < kDofCount; ++d) {
    log_p -= 0.5 * eps[d] * eps[d] / variance_[d] +
             0.5 * std::log(2.0 * std::numbers::pi * variance_[d]);
  }
  return log_p;
}

Eigen::VectorXd LinearGaussianPolicy::score(const double* records, int steps) const {
  if (!(variance_.array() > 0.0).all()) {
    throw InputError("linear_gaussian: the score needs every variance > 0 (no noise, no score)");
  }
  Gains sum = Gains::Zero();
  for (int t = 0; t < steps; ++t) {
    const double* r = records + static_cast<std::size_t>(t) * kRecordWidth;
    const Eigen::Map<const Eigen::Vector3d> eps(r);
    const Eigen::Map<const Eigen::Matrix<double, 6, 1>> feature(r + 3);
    sum += eps.cwiseQuotient(variance_) * feature.transpose();
  }
  Eigen::VectorXd out(kParameterCount);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 6; ++c) out[6 * r + c] = sum(r, c);
  }
  return out;
}

PolicyEntry linear_gaussian_policy_entry() {
  PolicyEntry e;
  e.name = "linear_gaussian";
  e.description =
      "linear Gaussian a ~ N(Theta (s - g), variance I) (seed eq. 1), Theta from the PD gains";
  e.params = {
      real_param("stiffness", 1.0, 0.0, 1e6, "K of the initial Theta [N/m, N m/rad]"),
      real_param("damping", 0.5, 0.0, 1e6, "D of the initial Theta [N s/m, N m s/rad]"),
      real_param("variance", 10.0, 0.0, 1e6, "Sigma = variance I3 (Table 2: 10) [N^2]"),
  };
  e.make = [](const ParamSet& p) -> std::unique_ptr<Policy> {
    LinearGaussianConfig c;
    c.stiffness = p.real("stiffness");
    c.damping = p.real("damping");
    c.variance = Eigen::Vector3d::Constant(p.real("variance"));
    return std::make_unique<LinearGaussianPolicy>(c);
  };
  return e;
}

}  // namespace peglab
