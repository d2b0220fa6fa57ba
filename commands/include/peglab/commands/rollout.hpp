#pragma once
// `peglab rollout`: one episode of a task on one engine with a policy, its outcome printed,
// the trajectory optionally as CSV.

#include <cstdint>
#include <string>
#include <vector>

#include "peglab/plugin/catalog.hpp"

namespace peglab {

/// `peglab rollout`: one episode, its outcome printed, the trajectory optionally as CSV.
struct RolloutArgs {
  std::string task = "peg_insertion";
  std::string backend = "box2d";
  std::string policy = "pd";
  std::vector<std::string> sets;  ///< "key=value" (task), "policy.key=value", "<backend>.key=value"
  std::string out;                ///< CSV path, "" for none
  std::uint64_t seed = 0;
};

int run_rollout(const Catalog& catalog, const RolloutArgs& args);

}  // namespace peglab
