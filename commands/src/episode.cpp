#include "episode.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "peglab/core/errors.hpp"

namespace peglab {
namespace {

constexpr const char* kTrajectoryColumns =
    "step,time,x,y,theta,vx,vy,omega,fx,fy,torque,contacts,max_penetration";

// The columns of each recorded body (<name>_x .. <name>_omega) after the observation's,
// written only for a task that records more than its actuated body
std::string body_columns(const std::vector<std::string>& recorded) {
  std::string columns;
  if (recorded.size() < 2) return columns;
  for (const std::string& name : recorded) {
    for (const char* q : {"x", "y", "theta", "vx", "vy", "omega"}) columns += "," + name + "_" + q;
  }
  return columns;
}

}  // namespace

// The state columns are the observation (the actuated body's state unless the task says
// otherwise), then, for a task with tracked bodies, every recorded body's state.
void write_trajectory_rows(std::FILE* f, const std::string& prefix, const Trajectory& tr,
                           const EpisodeSpec& ep) {
  for (int t = 0; t < tr.steps; ++t) {
    const auto ti = static_cast<std::size_t>(t);
    const State& s = tr.states[ti];
    const Action& a = tr.actions[ti];
    fmt::print(f, "{}{},{},{},{},{},{},{},{},{},{},{},{},{}", prefix, t, t * ep.control_period,
               s[0], s[1], s[2], s[3], s[4], s[5], a[0], a[1], a[2], tr.contacts[ti].count,
               tr.contacts[ti].max_penetration);
    if (tr.body_count > 1) {
      for (int i = 0; i < tr.body_count; ++i) {
        const State& b = tr.body(t, i);
        fmt::print(f, ",{},{},{},{},{},{}", b[0], b[1], b[2], b[3], b[4], b[5]);
      }
    }
    const double* r = tr.record(t);
    for (int k = 0; k < tr.record_width; ++k) fmt::print(f, ",{}", r[k]);
    fmt::print(f, "\n");
  }
}

// Opened before the episode runs, so that a bad --out costs nothing
std::FILE* open_for_writing(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError("--out '" + path + "' is a folder; give a file name");
  }
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    throw InputError(
        fmt::format("--out '{}': cannot write this file: {}", path, std::strerror(errno)));
  }
  return f;
}

void close_written(std::FILE* f, const std::string& path) {
  if (std::fclose(f) != 0) throw RunError("cannot write '" + path + "'");
}

std::string header_with(const std::string& first, const std::vector<std::string>& recorded,
                        const std::vector<std::string>& fields) {
  std::string header = first + kTrajectoryColumns + body_columns(recorded);
  for (const std::string& field : fields) header += "," + field;
  return header;
}

EpisodeOutcome run_episode(const Task& task, const PolicyEntry& policy_entry,
                           const ParamSet& policy_params, const BackendEntry& backend,
                           const ParamSet& settings, std::uint64_t seed, int repeats) {
  RolloutRunner runner(backend.create(settings), task);
  EpisodeOutcome out;
  const EpisodeSpec& ep = task.episode();
  double best = std::numeric_limits<double>::infinity();
  Trajectory scratch;
  for (int r = 0; r < repeats; ++r) {
    const std::unique_ptr<Policy> policy = policy_entry.make(policy_params);
    RandomStream rng(StreamKey{seed, 0, 0, 0});
    Trajectory& tr = r == 0 ? out.trajectory : scratch;
    const auto start = std::chrono::steady_clock::now();
    runner.run(*policy, rng, tr);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::min(best, seconds / (tr.steps * ep.substeps));
    if (r == 0) out.record_fields = policy->record_fields();
  }
  const Trajectory& tr = out.trajectory;
  out.seconds_per_physics_step = best;
  out.success = !tr.diverged && task.success(tr);
  out.cost = reported_cost(task, tr);
  for (int t = 0; t < tr.steps; ++t) {
    const ContactSummary& c = tr.contacts[static_cast<std::size_t>(t)];
    out.max_contacts = std::max(out.max_contacts, c.count);
    out.max_penetration = std::max(out.max_penetration, c.max_penetration);
  }
  for (int t = 0; t <= tr.steps; ++t) {  // speeds at the control steps x the physics step
    for (int i = 0; i < tr.body_count; ++i) {
      const State& st = tr.body(t, i);
      out.step_travel = std::max(out.step_travel, std::hypot(st[3], st[4]) * ep.physics_dt());
    }
  }
  out.recorded_bodies = recorded_body_names(task);
  return out;
}

}  // namespace peglab
