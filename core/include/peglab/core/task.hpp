#pragma once
// A task plugin: builds its scene through World only, and says what an episode is.

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "peglab/core/params.hpp"
#include "peglab/core/trajectory.hpp"
#include "peglab/core/types.hpp"
#include "peglab/core/world.hpp"

namespace peglab {

/// The fixed facts of one episode of a task.
struct EpisodeSpec {
  /// s0: the observation (Task::observe) of the bodies as defined, by default the actuated
  /// body's pose and velocity. Checked against the bodies when a run is set up.
  State initial_state = State::Zero();
  State goal = State::Zero();   ///< g, in the observation's coordinates
  int horizon = 300;            ///< control steps T
  double control_period = 0.1;  ///< [s] an action is held this long
  int substeps = 10;            ///< physics steps per control step
  Vec2 gravity{};               ///< [m/s^2]
  /// The smallest gap [m] the task's outcome depends on (e.g. a slot's clearance per
  /// side), 0 if none is declared. Refinement reports how far the controlled body moves in
  /// one physics step at impact against it: a step that crosses a good part of the gap
  /// decides contacts by its own size.
  double clearance = 0.0;
  /// Divergence guard: a rollout whose state is non-finite or leaves this box
  /// (|x|,|y| <= position_bound [m], |theta| <= angle_bound [rad],
  /// speeds <= speed_bound [m/s, rad/s]) is stopped and flagged.
  double position_bound = 1000.0;
  double angle_bound = 1000.0;
  double speed_bound = 1000.0;

  double physics_dt() const { return control_period / substeps; }

  /// The most physics steps one rollout may take (horizon x substeps): 1e7 steps is
  /// 10-40 s of one core on the engines here, so a larger request is almost surely a
  /// typo and would tie up a learner's whole budget. Checked by RolloutRunner and, with
  /// the file's line, by the experiment loader.
  static constexpr long long kMaxPhysicsSteps = 10'000'000;
  long long physics_steps(int substeps_override = 0) const {
    return static_cast<long long>(horizon) * (substeps_override > 0 ? substeps_override : substeps);
  }
};

/// Immutable once made, so one Task can serve many worlds on many threads.
///
/// A task's bodies play three parts. The *actuated* body is the one build() returns: the
/// policy's wrench (and any disturbance) acts on it. The *recorded* bodies are the actuated
/// one followed by tracked_bodies(): every rollout stores their states, and the divergence
/// guard watches them. The *observation* is what policies see and what the seed's costs
/// compare with the goal: observe() of the recorded states, by default the actuated body's
/// state. So a one-body task (the peg) declares nothing beyond build() and success(); a
/// pusher task tracks the pushed box, observes it and tests success on it.
class Task {
 public:
  virtual ~Task() = default;
  virtual const EpisodeSpec& episode() const = 0;
  /// Adds the scene's bodies to an empty world (fixed ones at any pose and angle); returns
  /// the actuated body, which must be dynamic.
  virtual BodyId build(World& world) const = 0;

  /// Names (BodyDef::name) of the dynamic bodies recorded after the actuated one, in this
  /// order. None by default. An unknown, fixed or repeated name is refused at set-up.
  virtual std::vector<std::string> tracked_bodies() const { return {}; }

  /// The observation from the recorded states (bodies[0] the actuated body, then
  /// tracked_bodies() in order): what policies act on, what Trajectory::states holds and
  /// the seed's costs measure against episode().goal. Default: the actuated body's state.
  /// Must be a pure function of its argument (it is called on many threads).
  virtual State observe(std::span<const State> bodies) const { return bodies[0]; }

  /// Whether a finished noise-free rollout (not diverged) counts as done. It sees the
  /// observations (rollout.final_state()) and every recorded body (rollout.body()).
  virtual bool success(const Trajectory& rollout) const = 0;

  /// The task's own state cost q_t at step t = 0..rollout.steps, or nullopt (the default)
  /// to keep the seed's forms on the observation: eq. 2-3 (sum ||s_t - g||^2) for the
  /// linear policy and the rollout's reported cost, eq. 12 (Q sum_d |s_t,d - g_d|) for the
  /// DMP. When declared, the linear policy's cost is sum_t q_t and the DMP's state term is
  /// Q q_t ([cost] state_cost) with terminal term terminal_cost q_T; the control terms of
  /// eq. 11 and 16 stay the learner's. A task declares it for every step or for none.
  virtual std::optional<double> state_cost(const Trajectory& rollout, int t) const;

  /// Distance of the pose (x, y, theta) from the goal pose (theta in rad, unweighted).
  double pose_distance(const State& s) const;
};

/// The task's state costs q_0..q_steps of a rollout (Task::state_cost), or nullopt when the
/// task keeps the seed's forms. RunError if it declares some steps only, or a value that is
/// negative, or not finite on a rollout that did not diverge (a cost a learner would trust).
std::optional<Eigen::VectorXd> declared_state_costs(const Task& task, const Trajectory& rollout);

/// The cost a rollout is reported with (peglab rollout, compare, learning curves of the
/// noise-free policy): the sum of the task's declared state costs, else eq. 2-3 of the
/// observation against the goal.
double reported_cost(const Task& task, const Trajectory& rollout);

struct TaskEntry {
  std::string name;
  std::string description;  ///< one line
  std::vector<ParamSpec> params;
  std::function<std::unique_ptr<Task>(const ParamSet&)> make;

  /// A ParamSet with this task's specs, at their defaults.
  ParamSet default_params() const { return ParamSet("task '" + name + "'", params); }
};

}  // namespace peglab
