#pragma once
// A policy maps (control step, observation) to an action on the actuated body; the
// observation is the task's (Task::observe), by default the actuated body's state. A
// stochastic policy draws its noise from the stream it is given and writes what learners
// need about each step into a per-step record (its layout is the policy's own, documented
// by record_fields()).
//
// A policy is *learnable* when its entry says how: its parameter vector theta (names, the
// initial value from its parameters), the policy at a theta with or without exploration,
// and the RolloutSample a learner sees of each rollout (LearnablePolicy below). A learning
// run asks for nothing else, so a plugin's policy is learned exactly like the built-in
// DMP and linear Gaussian policies, by every learner whose needs it serves.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "peglab/core/params.hpp"
#include "peglab/core/random.hpp"
#include "peglab/core/sample.hpp"
#include "peglab/core/task.hpp"
#include "peglab/core/types.hpp"

namespace peglab {

class Policy {
 public:
  virtual ~Policy() = default;
  /// Called before the first act() of each episode (precompute time-only terms here,
  /// so act() stays cheap and allocation-free).
  virtual void begin_episode(const EpisodeSpec& episode) = 0;
  /// The action for control step `step` (0-based) at observation s. Writes record_width()
  /// numbers to record (which is null when record_width() is 0).
  virtual Action act(int step, const State& s, RandomStream& rng, double* record) = 0;
  /// Numbers written per step into the record.
  virtual int record_width() const { return 0; }
  /// Names of the record's columns (size record_width()), for CSV headers.
  virtual std::vector<std::string> record_fields() const { return {}; }
};

/// The policy of a learning run at one theta, which can say what a learner sees of the
/// rollout it just ran.
class SampledPolicy : public Policy {
 public:
  /// The learner's numbers of `rollout`, which this policy ran on `task` (call it before the
  /// policy begins another episode: time-dependent terms are the episode's). The cost is
  /// the policy's own learning cost (e.g. the seed's eq. 2-3, 11-12 or 16-17).
  virtual RolloutSample sample(const Trajectory& rollout, const Task& task) const = 0;
};

/// A policy's parameter vector theta as a learner searches it, for one learning problem
/// (one task, one learner's needs). Immutable once made: make() is called from many
/// threads.
class LearnablePolicy {
 public:
  virtual ~LearnablePolicy() = default;
  /// theta_0; its size is the number of learned parameters n.
  virtual Eigen::VectorXd initial() const = 0;
  /// A name per entry of theta (n names), for CSV headers and reports.
  virtual std::vector<std::string> parameter_names() const = 0;
  /// Sizes of consecutive blocks of theta that share one basis (PI^2's per-DOF updates);
  /// empty: one block of n.
  virtual std::vector<int> groups() const { return {}; }
  /// R of the learning cost's control term (PI^2's path costs must use the R the
  /// rollouts' costs were computed with); 0 when the cost has no control term.
  virtual double control_cost() const { return 0.0; }
  /// The policy at theta: with the exploration the learner needs, or none when noise_free.
  /// InputError on a theta of the wrong size or with a non-finite entry.
  virtual std::unique_ptr<SampledPolicy> make(const Eigen::VectorXd& theta,
                                              bool noise_free) const = 0;
};

/// What a learnable policy is made from.
struct LearnableSetup {
  const ParamSet& policy;  ///< the policy's parameters: [policy], then [policy.<learner>]
  const ParamSet& cost;    ///< the learning cost's parameters ([cost], Learnable::cost_params)
  SampleNeeds needs;       ///< what the learner needs of each rollout (one of `serves`)
  const Task& task;        ///< the task it is learned on
};

/// How a policy entry is learned. Not learnable while `make` is empty.
struct Learnable {
  /// The learner needs it can serve; a learner needing another is refused, naming it.
  std::vector<SampleNeeds> serves;
  /// The parameters of its learning cost, an experiment file's [cost]; none: [cost] is
  /// refused for this policy.
  std::vector<ParamSpec> cost_params;
  /// Policy parameters that a learning run chooses itself (e.g. the DMP's exploration
  /// mode, set from the learner's needs); an experiment file setting one is refused.
  std::vector<std::string> chosen_by_learner;
  /// InputError when the parameters do not make a learnable policy (e.g. two lists whose
  /// lengths must agree); the caller adds the file and table.
  std::function<std::unique_ptr<LearnablePolicy>(const LearnableSetup&)> make;

  bool serves_needs(SampleNeeds needs) const;
};

struct PolicyEntry {
  std::string name;
  std::string description;  ///< one line
  std::vector<ParamSpec> params;
  std::function<std::unique_ptr<Policy>(const ParamSet&)> make;
  Learnable learnable;  ///< how learners search it; empty for a policy that is not learned

  ParamSet default_params() const { return ParamSet("policy '" + name + "'", params); }
  bool is_learnable() const { return static_cast<bool>(learnable.make); }
};

}  // namespace peglab
