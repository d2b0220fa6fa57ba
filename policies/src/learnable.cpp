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

class SampledDmp final : public SampledPolicy {
 public:
  SampledDmp(const DmpConfig& config, const DmpCostSpec& cost, const Eigen::VectorXd& theta)
      : policy_(config), cost_(cost) {
    set_dmp_parameters(policy_, cost_.learned, theta);
  }
  void begin_episode(const EpisodeSpec& episode) override { policy_.begin_episode(episode); }
  Action act(int step, const State& s, RandomStream& rng, double* record) override {
    return policy_.act(step, s, rng, record);
  }
  int record_width() const override { return policy_.record_width(); }
  std::vector<std::string> record_fields() const override { return policy_.record_fields(); }
  RolloutSample sample(const Trajectory& rollout, const Task& task) const override {
    return dmp_sample(policy_, rollout, task.episode().goal, cost_,
                      declared_state_costs(task, rollout));
  }

 private:
  DmpPolicy policy_;
  DmpCostSpec cost_;
};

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
    if (!noise_free) return std::make_unique<SampledDmp>(config_, cost_, theta);
    DmpConfig quiet = config_;
    quiet.exploration = Exploration::none;
    return std::make_unique<SampledDmp>(quiet, cost_, theta);
  }

 private:
  DmpConfig config_;
  DmpCostSpec cost_;
  Eigen::VectorXd initial_;
  std::vector<int> groups_;
};

class SampledLinear final : public SampledPolicy {
 public:
  SampledLinear(const LinearGaussianConfig& config, const Eigen::VectorXd& theta)
      : policy_(config) {
    policy_.set_parameters(theta);
  }
  void begin_episode(const EpisodeSpec& episode) override { policy_.begin_episode(episode); }
  Action act(int step, const State& s, RandomStream& rng, double* record) override {
    return policy_.act(step, s, rng, record);
  }
  int record_width() const override { return policy_.record_width(); }
  std::vector<std::string> record_fields() const override { return policy_.record_fields(); }
  RolloutSample sample(const Trajectory& rollout, const Task& task) const override {
    return linear_gaussian_sample(policy_, rollout, task.episode().goal,
                                  declared_state_costs(task, rollout));
  }

 private:
  LinearGaussianPolicy policy_;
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
    if (!noise_free) return std::make_unique<SampledLinear>(config_, theta);
    LinearGaussianConfig quiet = config_;
    quiet.variance.setZero();
    return std::make_unique<SampledLinear>(quiet, theta);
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
