#include "peglab/policies/learnable.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "peglab/core/errors.hpp"
#include "peglab/policies/builtin.hpp"
#include "peglab/policies/samples.hpp"

namespace peglab {
namespace {

// The DMP exploration that gives a learner the samples it needs (seed section 4.1): PI^2
// explores in parameter space (eq. 8), REINFORCE in action space (eq. 13; the seed found
// parameter-space noise too much for it); FD and the black-box learners perturb theta
// themselves and run the policy without noise.
Exploration exploration_for(SampleNeeds needs) {
  switch (needs) {
    case SampleNeeds::parameter_noise:
      return Exploration::parameter;
    case SampleNeeds::score:
      return Exploration::action;
    case SampleNeeds::cost:
      break;
  }
  return Exploration::none;
}

// A built-in policy at one theta, and what a learner sees of its rollouts: `Sample` turns
// the policy's trajectory into the learner's numbers (samples.hpp)
template <class P, class Sample>
class Sampled final : public SampledPolicy {
 public:
  Sampled(P policy, Sample sample) : policy_(std::move(policy)), sample_(std::move(sample)) {}
  void begin_episode(const EpisodeSpec& episode) override { policy_.begin_episode(episode); }
  Action act(int step, const State& s, RandomStream& rng, double* record) override {
    return policy_.act(step, s, rng, record);
  }
  int record_width() const override { return policy_.record_width(); }
  std::vector<std::string> record_fields() const override { return policy_.record_fields(); }
  RolloutSample sample(const Trajectory& rollout, const Task& task) const override {
    return sample_(policy_, rollout, task);
  }

 private:
  P policy_;
  Sample sample_;
};

template <class P, class Sample>
std::unique_ptr<SampledPolicy> sampled(P policy, Sample sample) {
  return std::make_unique<Sampled<P, Sample>>(std::move(policy), std::move(sample));
}

DmpPolicy dmp_at(const DmpConfig& config, const std::vector<Dof>& dofs,
                 const Eigen::VectorXd& theta) {
  DmpPolicy policy(config);
  set_dmp_parameters(policy, dofs, theta);
  return policy;
}

class DmpLearnable final : public LearnablePolicy {
 public:
  DmpLearnable(DmpConfig config, DmpCostSpec cost) : config_(std::move(config)), cost_(cost) {
    // noise only where theta is learned: the other DOFs run their deterministic DMP
    config_.explored = {false, false, false};
    for (const Dof d : cost_.learned) config_.explored[static_cast<std::size_t>(d)] = true;
    const DmpPolicy prototype(config_);
    initial_ = dmp_parameters(prototype, cost_.learned);
    groups_ = dmp_parameter_groups(prototype, cost_.learned);
  }
  Eigen::VectorXd initial() const override { return initial_; }
  std::vector<std::string> parameter_names() const override {
    std::vector<std::string> names;
    const std::size_t p = config_.centres.size();
    for (const Dof d : cost_.learned) {
      for (std::size_t j = 0; j < p; ++j) {
        names.push_back(p == 1 ? fmt::format("theta_{}", dof_name(d))
                               : fmt::format("theta_{}_{}", dof_name(d), j));
      }
    }
    return names;
  }
  std::vector<int> groups() const override { return groups_; }
  double control_cost() const override { return cost_.control_cost; }
  std::unique_ptr<SampledPolicy> make(const Eigen::VectorXd& theta,
                                      bool noise_free) const override {
    DmpConfig config = config_;
    if (noise_free) config.exploration = Exploration::none;
    return sampled(dmp_at(config, cost_.learned, theta),
                   [cost = cost_](const DmpPolicy& p, const Trajectory& tr, const Task& task) {
                     return dmp_sample(p, tr, task.episode().goal, cost,
                                       declared_state_costs(task, tr));
                   });
  }

 private:
  DmpConfig config_;
  DmpCostSpec cost_;
  Eigen::VectorXd initial_;
  std::vector<int> groups_;
};

class LinearLearnable final : public LearnablePolicy {
 public:
  explicit LinearLearnable(const LinearGaussianConfig& config)
      : config_(config), initial_(LinearGaussianPolicy(config).parameters()) {}
  Eigen::VectorXd initial() const override { return initial_; }
  std::vector<std::string> parameter_names() const override {
    std::vector<std::string> names;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 6; ++c) names.push_back(fmt::format("Theta_{}_{}", r, c));
    }
    return names;
  }
  std::unique_ptr<SampledPolicy> make(const Eigen::VectorXd& theta,
                                      bool noise_free) const override {
    LinearGaussianConfig config = config_;
    if (noise_free) config.variance.setZero();
    LinearGaussianPolicy policy(config);
    policy.set_parameters(theta);
    return sampled(std::move(policy), [](const LinearGaussianPolicy& p, const Trajectory& tr,
                                         const Task& task) {
      return linear_gaussian_sample(p, tr, task.episode().goal, declared_state_costs(task, tr));
    });
  }

 private:
  LinearGaussianConfig config_;
  Eigen::VectorXd initial_;
};

}  // namespace

const char* dof_name(Dof dof) {
  switch (dof) {
    case Dof::x:
      return "x";
    case Dof::y:
      return "y";
    case Dof::theta:
      return "theta";
  }
  return "?";
}

std::vector<Dof> dofs_from_names(const std::vector<std::string>& names, const std::string& key) {
  std::vector<Dof> dofs;
  for (const std::string& name : names) {
    const Dof dof = name == "x" ? Dof::x : name == "y" ? Dof::y : Dof::theta;
    if (name != "x" && name != "y" && name != "theta") {
      throw ParamError(key, "unknown DOF '" + name + "' in '" + key + "'; known: x, y, theta");
    }
    if (std::find(dofs.begin(), dofs.end(), dof) != dofs.end()) {
      throw ParamError(key, "DOF '" + name + "' is listed twice in '" + key + "'");
    }
    dofs.push_back(dof);
  }
  return dofs;
}

Learnable dmp_learnable() {
  Learnable l;
  l.serves = {SampleNeeds::cost, SampleNeeds::score, SampleNeeds::parameter_noise};
  l.cost_params = {
      real_param("state_cost", 100.0, 0.0, 1e9, "Q (Table 1)"),
      real_param("control_cost", 1.0, 0.0, 1e9, "R (Table 1)"),
      real_param("terminal_cost", 0.0, 0.0, 1e9, "weight of |s_T - g| added at the end (PI^2)")};
  l.chosen_by_learner = {"exploration"};
  l.make = [](const LearnableSetup& setup) -> std::unique_ptr<LearnablePolicy> {
    DmpConfig config = dmp_config_from(setup.policy);
    config.exploration = exploration_for(setup.needs);
    DmpCostSpec cost;
    cost.learned = dofs_from_names(setup.policy.texts("learned_dofs"), "learned_dofs");
    cost.state_cost = setup.cost.real("state_cost");
    cost.control_cost = setup.cost.real("control_cost");
    cost.terminal_cost = setup.cost.real("terminal_cost");
    return std::make_unique<DmpLearnable>(std::move(config), cost);
  };
  return l;
}

Learnable linear_gaussian_learnable() {
  Learnable l;
  l.serves = {SampleNeeds::cost, SampleNeeds::score};
  l.make = [](const LearnableSetup& setup) -> std::unique_ptr<LearnablePolicy> {
    LinearGaussianConfig config;
    config.stiffness = setup.policy.real("stiffness");
    config.damping = setup.policy.real("damping");
    // a learner that needs only costs runs the policy without noise
    config.variance = Eigen::Vector3d::Constant(
        setup.needs == SampleNeeds::cost ? 0.0 : setup.policy.real("variance"));
    return std::make_unique<LinearLearnable>(config);
  };
  return l;
}

}  // namespace peglab
