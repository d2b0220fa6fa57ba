#pragma once
// Inside the command line (not installed): one episode as rollout and compare run it (the
// same world, policy and stream), and its trajectory as CSV rows.

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "peglab/core/backend.hpp"
#include "peglab/core/policy.hpp"
#include "peglab/core/rollout.hpp"

namespace peglab {

struct EpisodeOutcome {
  Trajectory trajectory;
  bool success = false;
  double cost = 0.0;
  int max_contacts = 0;
  double max_penetration = 0.0;
  double seconds_per_physics_step = 0.0;  // fastest of the repeats
  double step_travel = 0.0;               // [m] largest distance covered in one physics step
  std::vector<std::string> record_fields;
  std::vector<std::string> recorded_bodies;  // names: the actuated body, then the tracked

  /// The rule for an outcome the physics step cannot be trusted with: somewhere the
  /// controlled body covers more than the task's clearance in one physics step, so which
  /// contacts happen is decided by the step's size (a 1 s step can "insert" on Box2D).
  bool unresolved(const EpisodeSpec& ep) const {
    return ep.clearance > 0.0 && step_travel > ep.clearance;
  }
};

/// Runs the same episode `repeats` times on one world (reset each time); keeps the first
/// trajectory and the fastest wall time. Every repeat must be identical (exact reset).
EpisodeOutcome run_episode(const Task& task, const PolicyEntry& policy_entry,
                           const ParamSet& policy_params, const BackendEntry& backend,
                           const ParamSet& settings, std::uint64_t seed, int repeats);

/// The CSV header: `first` (e.g. "backend,"), the trajectory's columns, each recorded
/// body's when the task tracks one, then the policy's record fields.
std::string header_with(const std::string& first, const std::vector<std::string>& recorded,
                        const std::vector<std::string>& fields);
/// One row per control step; prefix (e.g. "box2d,") starts every row when not empty.
void write_trajectory_rows(std::FILE* f, const std::string& prefix, const Trajectory& tr,
                           const EpisodeSpec& ep);
/// Opened before the episode runs, so that a bad --out costs nothing (InputError).
std::FILE* open_for_writing(const std::string& path);
void close_written(std::FILE* f, const std::string& path);

}  // namespace peglab
