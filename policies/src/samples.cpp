#include "peglab/policies/samples.hpp"

#include <cmath>

#include "peglab/core/errors.hpp"
#include "peglab/policies/costs.hpp"

namespace peglab {

Eigen::VectorXd dmp_parameters(const DmpPolicy& policy, const std::vector<Dof>& dofs) {
  const int p = policy.basis_count();
  Eigen::VectorXd theta(static_cast<Eigen::Index>(dofs.size()) * p);
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    const std::vector<double>& w = policy.config().weights[static_cast<std::size_t>(dofs[i])];
    for (int j = 0; j < p; ++j) theta[static_cast<Eigen::Index>(i) * p + j] = w[j];
  }
  return theta;
}

void set_dmp_parameters(DmpPolicy& policy, const std::vector<Dof>& dofs,
                        const Eigen::VectorXd& theta) {
  const int p = policy.basis_count();
  if (theta.size() != static_cast<Eigen::Index>(dofs.size()) * p) {
    throw InputError("dmp: expected " + std::to_string(dofs.size() * static_cast<std::size_t>(p)) +
                     " learned weights, got " + std::to_string(theta.size()));
  }
  if (!theta.allFinite()) throw InputError("dmp: learned weights must be finite");
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    const auto block = theta.segment(static_cast<Eigen::Index>(i) * p, p);
    policy.set_weights(dofs[i], std::vector<double>(block.begin(), block.end()));
  }
}

std::vector<int> dmp_parameter_groups(const DmpPolicy& policy, const std::vector<Dof>& dofs) {
  return std::vector<int>(dofs.size(), policy.basis_count());
}

void dmp_raw_activations(const DmpConfig& config, double z, double* out) {
  for (std::size_t j = 0; j < config.centres.size(); ++j) {
    const double d = z - config.centres[j];
    out[j] = std::exp(-config.widths[j] * d * d);
  }
}

RolloutSample dmp_exploration_sample(const DmpPolicy& policy, const Trajectory& trajectory,
                                     const std::vector<Dof>& dofs) {
  const DmpConfig& config = policy.config();
  const int p = policy.basis_count();
  const int steps = trajectory.steps;
  const auto n = static_cast<Eigen::Index>(dofs.size()) * p;
  const bool has_record = config.exploration != Exploration::none;
  const int noise_width = config.exploration == Exploration::parameter ? p
                          : config.exploration == Exploration::action  ? 1
                                                                       : 0;
  if (has_record && trajectory.record_width != kDofCount * (noise_width + p)) {
    throw InputError("dmp: the trajectory's records are not this DMP's (width " +
                     std::to_string(trajectory.record_width) + ")");
  }
  const double variance = config.variance;
  const bool has_score = has_record && variance > 0.0;

  RolloutSample out;
  out.diverged = trajectory.diverged;
  out.basis.resize(steps, n);
  out.activation.resize(steps, n);
  if (config.exploration == Exploration::parameter) out.noise.resize(steps, n);
  if (has_score) out.score = Eigen::VectorXd::Zero(n);

  std::vector<double> psi(static_cast<std::size_t>(p));
  for (int t = 0; t < steps; ++t) {
    dmp_raw_activations(config, policy.phase(t), psi.data());
    const double* record = has_record ? trajectory.record(t) : nullptr;
    for (std::size_t i = 0; i < dofs.size(); ++i) {
      const int d = static_cast<int>(dofs[i]);
      const Eigen::Index col = static_cast<Eigen::Index>(i) * p;
      // the basis the rollout used: from the record, or (no record) from the policy
      const double* b = record != nullptr ? record + d * (noise_width + p) + noise_width
                                          : policy.basis(dofs[i], t);
      const double* eps = record != nullptr ? record + d * (noise_width + p) : nullptr;
      double bb = 0.0, beps = 0.0;
      for (int j = 0; j < p; ++j) {
        out.basis(t, col + j) = b[j];
        out.activation(t, col + j) = psi[static_cast<std::size_t>(j)];
        bb += b[j] * b[j];
        if (config.exploration == Exploration::parameter) {
          out.noise(t, col + j) = eps[j];
          beps += b[j] * eps[j];
        }
      }
      if (!has_score) continue;
      for (int j = 0; j < p; ++j) {
        if (config.exploration == Exploration::action) {
          // eq. 15: grad log N(a; mu + b^T theta, sigma^2) = eps b / sigma^2
          out.score[col + j] += b[j] * eps[0] / variance;
        } else if (bb > 0.0) {
          // eq. 10: grad log N(a; mu + b^T theta, sigma^2 b^T b) = (b^T eps) b / (sigma^2 b^T b)
          out.score[col + j] += beps * b[j] / (variance * bb);
        }
      }
    }
  }
  return out;
}

RolloutSample dmp_sample(const DmpPolicy& policy, const Trajectory& trajectory, const State& goal,
                         const DmpCostSpec& spec,
                         const std::optional<Eigen::VectorXd>& task_costs) {
  RolloutSample out = dmp_exploration_sample(policy, trajectory, spec.learned);
  const int steps = trajectory.steps;
  if (task_costs && task_costs->size() != steps + 1) {
    throw RunError("dmp_sample: " + std::to_string(task_costs->size()) +
                   " task state costs for a rollout of " + std::to_string(steps) + " steps");
  }
  const Eigen::VectorXd q = task_costs ? Eigen::VectorXd(spec.state_cost * *task_costs)
                                       : dof_distance_costs(trajectory, goal, spec.cost_dofs,
                                                            spec.state_cost);  // s_0..s_T
  const Eigen::VectorXd theta = dmp_parameters(policy, spec.learned);
  const double control =
      policy.config().exploration == Exploration::parameter
          ? parameter_exploration_control_cost(theta, out.noise, spec.control_cost)  // eq. 11
          : action_exploration_control_cost(theta, spec.control_cost, steps);        // eq. 16
  out.step_costs = q.tail(steps);  // q of s_1..s_T
  double final_distance = 0.0;
  if (task_costs) {
    final_distance = (*task_costs)[steps];
  } else {
    const State& final_state = trajectory.final_state();
    for (Dof d : spec.cost_dofs) {
      final_distance += std::abs(final_state[static_cast<int>(d)] - goal[static_cast<int>(d)]);
    }
  }
  out.terminal_cost = spec.terminal_cost * final_distance;
  out.cost = q.sum() + control;
  return out;
}

RolloutSample linear_gaussian_sample(const LinearGaussianPolicy& policy,
                                     const Trajectory& trajectory, const State& goal,
                                     const std::optional<Eigen::VectorXd>& task_costs) {
  if (trajectory.record_width != LinearGaussianPolicy::kRecordWidth) {
    throw InputError("linear_gaussian: the trajectory's records are not this policy's (width " +
                     std::to_string(trajectory.record_width) + ")");
  }
  RolloutSample out;
  out.cost = task_costs ? task_costs->sum() : squared_distance_cost(trajectory, goal);  // eq. 2-3
  out.diverged = trajectory.diverged;
  if ((policy.variance().array() > 0.0).all()) {
    out.score = policy.score(trajectory.records.data(), trajectory.steps);
  }
  return out;
}

}  // namespace peglab
