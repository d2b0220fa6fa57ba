#pragma once
// Trajectories without an engine: a unit point mass per DOF, s_{t+1} from s_t and the
// policy's action by explicit Euler, so that a policy's records can be produced and read.

#include <cmath>
#include <numbers>

#include "peglab/core/policy.hpp"
#include "peglab/core/rollout.hpp"

namespace peglab::test {

inline EpisodeSpec peg_like_episode(int horizon) {
  EpisodeSpec e;
  e.initial_state << 0.0, 4.0, 0.0, 0.0, 0.0, 0.0;
  e.goal << 0.0, -9.0, -std::numbers::pi / 2, 0.0, 0.0, 0.0;
  e.horizon = horizon;
  e.control_period = 0.02;
  return e;
}

inline Trajectory fake_rollout(Policy& policy, const EpisodeSpec& e, const StreamKey& key) {
  Trajectory out;
  const auto horizon = static_cast<std::size_t>(e.horizon);
  out.record_width = policy.record_width();
  out.states.resize(horizon + 1);
  out.actions.resize(horizon);
  out.contacts.resize(horizon);
  out.records.resize(horizon * static_cast<std::size_t>(out.record_width));
  policy.begin_episode(e);
  RandomStream rng(key);
  State s = e.initial_state;
  out.states[0] = s;
  for (int t = 0; t < e.horizon; ++t) {
    const auto ti = static_cast<std::size_t>(t);
    double* record = out.record_width > 0
                         ? out.records.data() + ti * static_cast<std::size_t>(out.record_width)
                         : nullptr;
    const Action a = policy.act(t, s, rng, record);
    out.actions[ti] = a;
    for (int d = 0; d < 3; ++d) {
      s[d] += e.control_period * s[d + 3];
      s[d + 3] += e.control_period * a[d];
    }
    out.states[ti + 1] = s;
    out.steps = t + 1;
  }
  return out;
}

/// The central-difference gradient of f at x with step h: what an analytic score or
/// gradient is checked against.
template <class F>
Eigen::VectorXd central_differences(const F& f, const Eigen::VectorXd& x, double h) {
  Eigen::VectorXd gradient(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd up = x, down = x;
    up[i] += h;
    down[i] -= h;
    gradient[i] = (f(up) - f(down)) / (2 * h);
  }
  return gradient;
}

}  // namespace peglab::test
