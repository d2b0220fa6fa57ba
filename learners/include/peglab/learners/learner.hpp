#pragma once
// The ask/tell interface of a policy-search learner (FD, REINFORCE, PI^2, PI^BB, CEM,
// CMA-ES).
//
// A learner sees only numbers: the parameter vectors it proposes and, for each rollout,
// a RolloutSample (its costs and exploration records, peglab/core/sample.hpp). It never
// sees a task, an engine or a policy object; a learnable policy (peglab/core/policy.hpp)
// turns its own trajectory into a RolloutSample.
// The loop, written once by the caller (dmpbbo style):
//
//   for iteration = 0, 1, ...:
//     thetas = learner.ask();                          // one vector per rollout
//     for k: set the policy's parameters to thetas[k],
//            run rollout k with RandomStream({seed, run, iteration, k}),
//            batch[k] = the rollout's RolloutSample
//     info = learner.tell(batch);                      // same order as ask()
//
// Diverged or non-finite samples (see RolloutSample::usable) never enter an estimate;
// each learner documents what it does instead, and no NaN or infinity ever reaches theta:
// a non-finite update is refused (UpdateInfo::updated = false, with a message).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "peglab/core/params.hpp"
#include "peglab/core/random.hpp"
#include "peglab/core/sample.hpp"

namespace peglab {

/// What one tell() did.
struct UpdateInfo {
  bool updated = false;      ///< theta changed
  Eigen::VectorXd gradient;  ///< FD, REINFORCE: the estimate of grad J (size n); PI^2: empty
  Eigen::VectorXd update;    ///< the change this tell made to theta (zeros when !updated)
  /// Mean C over the samples that were not excluded (NaN when every sample was).
  double mean_cost = std::numeric_limits<double>::quiet_NaN();
  int used = 0;         ///< samples that entered the estimate
  int excluded = 0;     ///< samples left out: diverged, or with a non-finite number
  std::string message;  ///< why there was no update, or what was replaced; empty if all well
};

class Learner {
 public:
  virtual ~Learner() = default;
  /// The parameter vectors of the next batch. Calling ask() again before tell() returns
  /// the same batch (it depends only on theta, the iteration and the learner's key).
  virtual std::vector<Eigen::VectorXd> ask() = 0;
  /// The results of the batch, in ask()'s order; updates theta and advances the
  /// iteration. Throws RunError when the batch does not have the shape ask() implied.
  virtual UpdateInfo tell(const std::vector<RolloutSample>& batch) = 0;
  /// The current parameters theta.
  virtual const Eigen::VectorXd& parameters() const = 0;
  /// Moves theta (e.g. to evaluate an update at a grid of points, as in the seed's
  /// Figures 2-4). Throws InputError on a wrong size or a non-finite entry.
  virtual void set_parameters(const Eigen::VectorXd& theta) = 0;
  /// Number of tell() calls so far.
  virtual int iteration() const = 0;
  virtual std::string_view name() const = 0;
};

/// Whether a sample may enter an estimate: not flagged diverged and its cost finite.
/// (Each learner also checks the finiteness of the other fields it reads.)
bool usable(const RolloutSample& sample);

/// What a learner is made from, besides its own parameters: facts of the policy.
struct LearnerSetup {
  Eigen::VectorXd initial;  ///< theta_0; its size is the number of learned parameters n
  /// PI^2: sizes of consecutive parameter blocks, one block per controlled DOF with its
  /// own basis (e.g. {1, 1} for the seed's theta_y, theta_theta). Empty: one block of n.
  std::vector<int> groups;
  /// The learner's own random stream (FD's random perturbations). Give it a key that no
  /// rollout uses, e.g. learner_stream_key(seed, run).
  StreamKey key;
  /// R of the cost being minimised (an experiment's [cost] control_cost): PI^2's path
  /// cost S must use the R the rollouts' costs were computed with, so there is one R.
  double control_cost = 1.0;
};

/// A key for a learner's own stream, apart from every rollout's {seed, run, iteration, k}:
/// rollout = 2^64 - 1. The learner adds its iteration count to key.iteration.
inline StreamKey learner_stream_key(std::uint64_t seed, std::uint64_t run) {
  return StreamKey{seed, run, 0, ~std::uint64_t{0}};
}

struct LearnerEntry {
  std::string name;
  std::string description;  ///< one line
  SampleNeeds needs = SampleNeeds::cost;
  std::vector<ParamSpec> params;
  std::function<std::unique_ptr<Learner>(const ParamSet&, const LearnerSetup&)> make;
  /// Sets this learner's parameters so that one ask() proposes about `rollouts` rollouts:
  /// how one update is estimated from a fixed budget (a suite's landscape arrows). Empty:
  /// the learner cannot make such an estimate.
  std::function<void(ParamSet& params, int rollouts)> one_batch;

  ParamSet default_params() const { return ParamSet("learner '" + name + "'", params); }
};

}  // namespace peglab
