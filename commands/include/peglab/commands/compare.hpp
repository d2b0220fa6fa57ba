#pragma once
// `peglab compare`: the same episode on several engines, side by side.

#include <cstdint>
#include <string>
#include <vector>

#include "peglab/plugin/catalog.hpp"

namespace peglab {

/// `peglab compare`: the same episode on several backends, side by side.
struct CompareArgs {
  std::string task = "peg_insertion";
  std::vector<std::string> backends;  ///< empty: every built backend
  std::string policy = "pd";
  std::vector<std::string> sets;
  std::string out;
  std::uint64_t seed = 0;
  int repeats = 3;  ///< runs per backend for the wall time
};

int run_compare(const Catalog& catalog, const CompareArgs& args);

}  // namespace peglab
