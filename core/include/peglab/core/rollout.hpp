#pragma once
// One episode of a task on a world with a policy: reset, then for each control step
// observe, act, hold the wrench over the physics substeps. Buffers are reused from one
// run to the next, so the per-step loop does not allocate.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "peglab/core/disturbance.hpp"
#include "peglab/core/policy.hpp"
#include "peglab/core/random.hpp"
#include "peglab/core/task.hpp"
#include "peglab/core/world.hpp"

namespace peglab {

/// Whether s is finite and inside the episode's divergence box. A rollout is flagged when
/// its observation or any recorded body's state leaves it.
bool state_in_bounds(const State& s, const EpisodeSpec& episode);

/// A dynamic body may overlap another at the start by at most this much [m] (touching,
/// and rounding in a task's layout); more is refused when the scene is built.
inline constexpr double kStartOverlapTolerance = 1e-6;

/// The facts of a task's scene that every run relies on, checked when a RolloutRunner is
/// made (before any engine sees the scene), with an InputError naming the task's mistake:
/// `actuated` is one of `bodies` and dynamic (a fixed one would never move); body names
/// are unique; each of task.tracked_bodies() names a dynamic body other than the actuated
/// one, once; `episode.initial_state` is the observation of the bodies as defined (the
/// rollout starts from the bodies, while policies such as the DMP read initial_state);
/// every recorded body's start, the start observation and the goal lie inside the
/// divergence bounds (else every rollout is flagged at once); no dynamic body overlaps
/// another by more than kStartOverlapTolerance. Returns the recorded bodies: the actuated
/// one, then the tracked ones in order.
std::vector<BodyId> check_task_scene(const Task& task, const std::vector<BodyDef>& bodies,
                                     BodyId actuated);

/// The names of a task's recorded bodies (actuated first, then tracked), from its scene as
/// checked by check_task_scene (InputError as there).
std::vector<std::string> recorded_body_names(const Task& task);

/// A world with a task's scene built into it, ready to run episodes.
class RolloutRunner {
 public:
  /// Builds task's scene into world (which must be empty). substeps > 0 replaces the
  /// episode's physics substeps per control step (a refinement of the physics step that
  /// keeps the control period, so the same policy acts at the same times); 0 keeps them.
  /// InputError if a dynamic body starts overlapping another (kStartOverlapTolerance) or
  /// a rollout would exceed EpisodeSpec::kMaxPhysicsSteps.
  RolloutRunner(std::unique_ptr<World> world, const Task& task, int substeps = 0);

  /// Runs one episode from the task's initial state into out (buffers reused):
  /// start(), then advance() with the policy's action at each control step; at_instant
  /// (may be empty) is called with t = 0 after the reset and t + 1 after control step t,
  /// the world then at instant t (the rollout player reads every body and contact there).
  void run(Policy& policy, RandomStream& rng, Trajectory& out,
           const std::function<void(int)>& at_instant = {});

  /// Step by step, for a caller that chooses the actions itself (the Python gym
  /// environment): start() resets the world and records s_0 into out (records sized for
  /// record_width numbers per step, which the caller fills); advance() holds action a for
  /// one control step, records s_{t+1}, and returns whether the episode goes on (false
  /// once it diverged or reached the horizon; advancing an ended episode is a RunError).
  void start(Trajectory& out, int record_width = 0);
  bool advance(const Action& a, Trajectory& out);

  /// Outside pushes on the actuated body in the following episodes (disturbance.hpp),
  /// added to the policy's wrench; none by default. InputError on a non-finite or negative
  /// magnitude, time or duration.
  void set_disturbances(std::vector<Disturbance> disturbances);

  World& world() { return *world_; }
  const Task& task() const { return task_; }
  /// The body the policy's wrench acts on (Task::build's result).
  BodyId controlled_body() const { return body_; }
  /// The recorded bodies: the actuated one, then Task::tracked_bodies() in order.
  const std::vector<BodyId>& recorded_bodies() const { return recorded_; }
  /// Physics steps per control step in use.
  int substeps() const { return substeps_; }
  /// The physics step in use [s]: the control period over substeps().
  double physics_dt() const { return task_.episode().control_period / substeps_; }

 private:
  std::unique_ptr<World> world_;
  const Task& task_;
  BodyId body_{};
  std::vector<BodyId> recorded_;
  std::vector<State> scratch_;  // one instant of the recorded states
  int substeps_ = 1;
  double mass_ = 1.0;  // of the actuated body: an impulse dv is the force m dv / dt
  std::vector<Disturbance> disturbances_;
  // per disturbance in this episode: first physics step (global index; -1 not yet
  // known), steps it lasts, and its force
  struct Scheduled {
    long long start = -1;
    long long steps = 0;
    Vec2 force{};
  };
  std::vector<Scheduled> scheduled_;
  std::vector<std::size_t> active_;  // of scheduled_, those acting in this control step
  bool waiting_for_contact_ = false;
  bool ended_ = true;
  Wrench disturbance_at(long long step) const;         // sum of the active ones at a physics step
  void select_active(long long first, long long end);  // physics steps [first, end)
  long long steps_of(double seconds) const;            // rounded to whole physics steps
  // the recorded states of instant t into out, and their observation; false if any of
  // them (or the observation) left the divergence box
  bool observe(std::size_t t, Trajectory& out);
};

/// eq. 2-3 of the seed: C = sum_{t=0}^{T} ||s_t - g||^2 over the full state (observation).
double squared_distance_cost(const Trajectory& trajectory, const State& goal);

}  // namespace peglab
