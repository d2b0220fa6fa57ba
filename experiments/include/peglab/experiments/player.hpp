#pragma once
// The rollout player: one self-contained HTML page (inline script, a 2-D canvas, no
// network) that plays the same episode on several engines side by side, with play/pause, a
// scrubber, the step and time, and the contact points and normals of each control step
// (`peglab render`, and a suite's players/learned.html).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "peglab/core/policy.hpp"
#include "peglab/core/task.hpp"
#include "peglab/core/world.hpp"

namespace peglab {

/// One panel of a player: an episode of the task on a fresh world with a fresh policy.
struct PlayerRun {
  std::string label;  ///< the panel's name, e.g. "box2d (pi2, seed 1)"
  std::function<std::unique_ptr<World>()> make_world;
  std::function<std::unique_ptr<Policy>()> make_policy;
};

/// What the page's title says.
struct PlayerTitle {
  std::string task;
  std::string policy;
  std::uint64_t seed = 0;
};

/// The player page of the runs (each episode with stream {seed, 0, 0, 0}, as `peglab
/// rollout`); also returns the page's data as JSON (for the GIF).
std::string player_page(const Task& task, const std::vector<PlayerRun>& runs,
                        const PlayerTitle& title, std::string* data_json = nullptr);

}  // namespace peglab
