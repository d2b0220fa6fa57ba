#pragma once
// Small problems with known answers for the learner tests.

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "peglab/core/random.hpp"
#include "peglab/learners/learner.hpp"

namespace peglab::test {

/// J(theta) = (theta - theta*)^T A (theta - theta*); a rollout's cost is J plus
/// N(0, noise^2). Its central difference along any delta is exact:
/// J(theta + d) - J(theta - d) = 2 d^T grad J, grad J = 2 A (theta - theta*).
struct Quadratic {
  Eigen::MatrixXd a;
  Eigen::VectorXd optimum;
  double noise = 0.0;

  double value(const Eigen::VectorXd& theta) const {
    const Eigen::VectorXd e = theta - optimum;
    return e.dot(a * e);
  }
  Eigen::VectorXd gradient(const Eigen::VectorXd& theta) const {
    return 2.0 * a * (theta - optimum);
  }
  std::vector<RolloutSample> evaluate(const std::vector<Eigen::VectorXd>& thetas,
                                      std::uint64_t seed, std::uint64_t iteration) const {
    std::vector<RolloutSample> out(thetas.size());
    for (std::size_t k = 0; k < thetas.size(); ++k) {
      RandomStream rng(StreamKey{seed, 0, iteration, k});
      out[k].cost = value(thetas[k]) + noise * rng.normal();
    }
    return out;
  }
};

/// The scalar linear system x_{t+1} = x_t + u_t with the Gaussian policy
/// u_t = theta_0 x_t + theta_1 + eps_t, eps_t ~ N(0, sigma^2), over T steps from x_0, and
/// the cost C = sum_{t=1}^{T} x_t^2. With a = 1 + theta_0, c = theta_1 the mean and the
/// variance of x_t follow m_{t+1} = a m_t + c, v_{t+1} = a^2 v_t + sigma^2, so
/// J = sum_{t=1}^{T} (m_t^2 + v_t), and its gradient by forward differentiation of those
/// recursions (analytic, not estimated).
struct LinearSystem {
  double x0 = 1.0;
  double sigma = 0.3;
  int horizon = 5;

  double value(const Eigen::Vector2d& theta) const {
    const double a = 1.0 + theta[0], c = theta[1];
    double m = x0, v = 0.0, j = 0.0;
    for (int t = 0; t < horizon; ++t) {
      m = a * m + c;
      v = a * a * v + sigma * sigma;
      j += m * m + v;
    }
    return j;
  }
  Eigen::Vector2d gradient(const Eigen::Vector2d& theta) const {
    const double a = 1.0 + theta[0], c = theta[1];
    double m = x0, v = 0.0;
    double dm_da = 0.0, dm_dc = 0.0, dv_da = 0.0;
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    for (int t = 0; t < horizon; ++t) {
      // derivatives of the new m, v from the old ones (before they are overwritten)
      dm_da = m + a * dm_da;
      dm_dc = 1.0 + a * dm_dc;
      dv_da = 2.0 * a * v + a * a * dv_da;
      m = a * m + c;
      v = a * a * v + sigma * sigma;
      g[0] += 2.0 * m * dm_da + dv_da;
      g[1] += 2.0 * m * dm_dc;
    }
    return g;
  }
  /// One rollout: cost C and the score sum_t grad log pi = sum_t eps_t [x_t, 1] / sigma^2.
  RolloutSample rollout(const Eigen::VectorXd& theta, const StreamKey& key) const {
    RandomStream rng(key);
    RolloutSample s;
    s.score = Eigen::VectorXd::Zero(2);
    double x = x0;
    for (int t = 0; t < horizon; ++t) {
      const double eps = sigma * rng.normal();
      s.score[0] += eps * x / (sigma * sigma);
      s.score[1] += eps / (sigma * sigma);
      x = x + theta[0] * x + theta[1] + eps;
      s.cost += x * x;
    }
    return s;
  }
  std::vector<RolloutSample> batch(const std::vector<Eigen::VectorXd>& thetas, std::uint64_t seed,
                                   std::uint64_t iteration) const {
    std::vector<RolloutSample> out;
    for (std::size_t k = 0; k < thetas.size(); ++k) {
      out.push_back(rollout(thetas[k], StreamKey{seed, 0, iteration, k}));
    }
    return out;
  }
};

}  // namespace peglab::test
