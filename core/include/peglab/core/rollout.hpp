#pragma once
// One episode of a task on a world with a policy: reset, then for each control step
// observe, act, hold the wrench over the physics substeps. Buffers are reused from one
// run to the next, so the per-step loop does not allocate.

#include <memory>
#include <string>
#include <vector>

#include "peglab/core/disturbance.hpp"
#include "peglab/core/policy.hpp"
#include "peglab/core/random.hpp"
#include "peglab/core/task.hpp"
#include "peglab/core/world.hpp"

namespace peglab {

struct Trajectory {
  std::vector<State> states;             ///< s_0 .. s_steps (steps + 1 entries)
  std::vector<Action> actions;           ///< a_0 .. a_{steps-1}
  std::vector<double> records;           ///< steps x record_width, row-major
  std::vector<ContactSummary> contacts;  ///< after each control step
  int record_width = 0;
  int steps = 0;          ///< control steps actually run (< horizon if diverged)
  bool diverged = false;  ///< the divergence guard stopped the rollout
  int diverged_at = -1;   ///< control step after which the state was bad

  const State& final_state() const { return states[static_cast<std::size_t>(steps)]; }
  const double* record(int step) const {
    return records.data() + static_cast<std::size_t>(step) * static_cast<std::size_t>(record_width);
  }
};

/// Whether s is finite and inside the episode's divergence box.
bool state_in_bounds(const State& s, const EpisodeSpec& episode);

/// A dynamic body may overlap another at the start by at most this much [m] (touching,
/// and rounding in a task's layout); more is refused when the scene is built.
inline constexpr double kStartOverlapTolerance = 1e-6;

/// The facts of a task's scene that every run relies on, checked when a RolloutRunner is
/// made (before any engine sees the scene), with an InputError naming the task's mistake:
/// `controlled` is one of `bodies` and dynamic (a fixed one would never move); body names
/// are unique; `episode.initial_state` is the controlled body's defined pose and velocity
/// (the rollout starts from the body, while policies such as the DMP read initial_state);
/// start and goal lie inside the divergence bounds (else every rollout is flagged at
/// once); no dynamic body overlaps another by more than kStartOverlapTolerance.
void check_task_scene(const std::vector<BodyDef>& bodies, BodyId controlled,
                      const EpisodeSpec& episode);

/// A world with a task's scene built into it, ready to run episodes.
class RolloutRunner {
 public:
  /// Builds task's scene into world (which must be empty). substeps > 0 replaces the
  /// episode's physics substeps per control step (a refinement of the physics step that
  /// keeps the control period, so the same policy acts at the same times); 0 keeps them.
  /// InputError if a dynamic body starts overlapping another (kStartOverlapTolerance) or
  /// a rollout would exceed EpisodeSpec::kMaxPhysicsSteps.
  RolloutRunner(std::unique_ptr<World> world, const Task& task, int substeps = 0);

  /// Runs one episode from the task's initial state into out (buffers reused).
  void run(Policy& policy, RandomStream& rng, Trajectory& out);

  /// Outside pushes on the actuated body in the following episodes (disturbance.hpp),
  /// added to the policy's wrench; none by default. InputError on a non-finite or negative
  /// magnitude, time or duration.
  void set_disturbances(std::vector<Disturbance> disturbances);

  World& world() { return *world_; }
  const Task& task() const { return task_; }
  BodyId controlled_body() const { return body_; }
  /// Physics steps per control step in use.
  int substeps() const { return substeps_; }
  /// The physics step in use [s]: the control period over substeps().
  double physics_dt() const { return task_.episode().control_period / substeps_; }

 private:
  std::unique_ptr<World> world_;
  const Task& task_;
  BodyId body_{};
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
  Wrench disturbance_at(long long step) const;
};

/// eq. 2-3 of the seed: C = sum_{t=0}^{T} ||s_t - g||^2 over the full state.
double squared_distance_cost(const Trajectory& trajectory, const State& goal);

}  // namespace peglab
