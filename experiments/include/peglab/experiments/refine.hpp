#pragma once
// Refinement of the physics step (`peglab refine`, and the suites' [refinement]): the same
// episode - same task, policy, parameters and seed, so the same control period and the
// same controls at the same times - run on each engine over a ladder of physics substeps.
// A number that changes when the step is halved is a property of the discretisation, not
// of the engine; this says, per engine, where an episode stops changing.
//
// Definitions (all distances over the episode's control steps, in the pose (x, y, theta)
// with theta in rad, unweighted, as Task::pose_distance):
// - deviation of a rung: the largest distance, over the episode, between its trajectory and
//   the same engine's finest rung (infinite when either diverged);
// - step difference: the same against the next finer rung;
// - observed order of a rung k: log(d_k / d_{k+1}) / log(h_k / h_{k+1}) from the step
//   differences d and physics steps h (Richardson's estimate; exact for a geometric
//   ladder such as 1, 2, 4, ...); the engine's order is the median over the rungs from its
//   converged step up;
// - converged step: the coarsest rung from which every finer rung has the finest rung's
//   outcome and a deviation under the tolerance (the finest rung alone is no evidence:
//   then "not converged");
// - with perturbation: each rung's episode is rerun `samples` times with every dynamic
//   body's start (x, y, theta) moved by independent uniform offsets in [-eps, eps] (m and
//   rad); the verdict is `indeterminate` when at the finest rung a perturbed outcome
//   differs from the unperturbed one or a perturbed final pose lies further than the
//   tolerance from it, or when the two finest rungs have different outcomes (it never
//   settles).

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "peglab/core/rollout.hpp"

namespace peglab {

/// What an episode ended as.
enum class Outcome { success, failure, diverged };
const char* outcome_name(Outcome outcome);

/// The default ladder: 1, 2, 4, ..., 256 substeps.
std::vector<int> default_substep_ladder();

struct RefinementSettings {
  std::vector<int> substeps = default_substep_ladder();  ///< ascending, >= 2 rungs
  double tolerance = 0.01;    ///< [m or rad] deviation under which a rung has converged
  double perturbation = 0.0;  ///< eps of the start perturbation [m, rad]; 0: none
  int samples = 0;            ///< perturbed reruns per rung
  int jobs = 1;               ///< episodes run in parallel (results do not depend on it)
};

/// One episode of the study, as a caller runs it: on `backend` at `substeps` per control
/// step, with the start perturbed by `perturbation` (the offsets drawn from `sample`; sample
/// 0 is never perturbed). Returns the trajectory and whether it succeeded.
struct StudyEpisode {
  Trajectory trajectory;
  bool success = false;
};
using EpisodeRunner = std::function<StudyEpisode(const std::string& backend, int substeps,
                                                 double perturbation, int sample)>;

struct Rung {
  int substeps = 0;
  double dt = 0.0;  ///< [s]
  Outcome outcome = Outcome::failure;
  int diverged_at = -1;
  State final_state = State::Zero();
  double deviation = 0.0;                                             ///< from the finest rung
  double step_difference = std::numeric_limits<double>::quiet_NaN();  ///< to the next finer
  double order = std::numeric_limits<double>::quiet_NaN();
  double impact_speed = 0.0;     ///< [m/s] see impact_speed()
  double max_penetration = 0.0;  ///< [m] deepest over the episode
  int perturbed = 0;             ///< perturbed reruns
  int perturbed_successes = 0;
  int perturbed_outcome_changes = 0;  ///< reruns whose outcome differs from this rung's
  double perturbed_spread = 0.0;      ///< [m, rad] farthest perturbed final pose from this one
};

struct EngineLadder {
  std::string backend;
  std::vector<Rung> rungs;   ///< in ladder order; the last is the finest
  int converged_index = -1;  ///< -1: not converged within the ladder
  double order = std::numeric_limits<double>::quiet_NaN();
  std::string verdict;  ///< "converged", "not converged" or "indeterminate"
  std::string reason;   ///< one line: why the verdict
  int converged_substeps() const {
    return converged_index < 0 ? 0 : rungs[static_cast<std::size_t>(converged_index)].substeps;
  }
};

struct RefinementStudy {
  RefinementSettings settings;
  double control_period = 0.0;
  double clearance = 0.0;  ///< the task's declared clearance [m], 0 if none
  std::vector<EngineLadder> engines;
  /// engine index pairs (a < b), in order
  std::vector<std::pair<int, int>> pairs;
  /// [rung][pair]: largest distance over the episode between the two engines' trajectories
  std::vector<std::vector<double>> pair_distance;
  /// per rung: the largest of pair_distance
  std::vector<double> cross_engine;
  /// per rung: whether every engine had the same outcome
  std::vector<bool> outcomes_agree;
};

/// The most physics substeps per control step a refinement ladder may ask for.
inline constexpr int kMaxSubsteps = 100000;

/// InputError unless the ladder has two or more strictly increasing substeps in [1,
/// kMaxSubsteps] and, given an episode, its finest rung keeps a rollout within
/// EpisodeSpec::kMaxPhysicsSteps. The one check of `peglab refine --substeps` and a
/// suite's [refinement] substeps.
void validate_ladder(const std::vector<int>& ladder, const EpisodeSpec* episode = nullptr);

/// validate_ladder, and the tolerance finite and > 0, the perturbation and samples >= 0.
void validate_refinement(const RefinementSettings& settings);

/// Runs the ladder on every backend (episodes in parallel) and analyses it as above.
RefinementStudy run_refinement(const std::vector<std::string>& backends,
                               const RefinementSettings& settings, const EpisodeRunner& run,
                               double control_period, double clearance);

/// Largest pose distance between two trajectories over their common control steps
/// (infinite if either diverged).
double trajectory_distance(const Trajectory& a, const Trajectory& b);

/// The impact speed [m/s]: the fastest speed of the controlled body at the start of a
/// control step at whose end it touches something (0 without contacts). Times the physics
/// step, it is how far one step moves the body into a contact.
double impact_speed(const Trajectory& trajectory);

/// Wraps a backend's world so that every dynamic body added to it starts at its defined
/// pose moved by uniform offsets in [-eps, eps] (x, y [m], theta [rad]) drawn from key.
std::unique_ptr<World> perturbed_world(std::unique_ptr<World> world, double eps,
                                       const StreamKey& key);

/// The world of one episode of a ladder (an EpisodeRunner's): `world` itself when eps is
/// 0, else perturbed by eps from the stream {stream, substeps, 1, sample}, so that every
/// rung and sample of a ladder draws its own start (the refine command's stream is its
/// --seed, the refinement study's the point's index).
std::unique_ptr<World> ladder_world(std::unique_ptr<World> world, double eps, std::uint64_t stream,
                                    int substeps, int sample);

/// The human-readable ladder tables.
std::string describe_study(const RefinementStudy& study);
/// One CSV row per backend and rung (header included).
std::string study_csv(const RefinementStudy& study);

}  // namespace peglab
