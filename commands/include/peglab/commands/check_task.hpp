#pragma once
// `peglab check-task NAME`: a task's conformance check. The scene is checked once
// (check_task_scene: a dynamic controlled body, unique names, initial_state = the body's
// definition, start and goal inside the divergence bounds, no overlap at the start); then on
// every built backend (or --backends) the task is built, one rollout of the policy runs to
// the horizon with finite states and no divergence, and reruns on the same world (after
// reset) and on a fresh world must give bit-identical trajectories.

#include <cstdint>
#include <string>
#include <vector>

#include "peglab/plugin/catalog.hpp"

namespace peglab {

struct CheckTaskArgs {
  std::string task;
  std::vector<std::string> backends;  ///< empty: every built backend
  std::string policy = "pd";
  std::vector<std::string> sets;  ///< as rollout's --set
  std::uint64_t seed = 0;
};

/// Prints one line per check; returns 0 when every check passed, 1 otherwise. An unknown
/// name or a bad --set is an InputError (exit 2).
int run_check_task(const Catalog& catalog, const CheckTaskArgs& args);

}  // namespace peglab
