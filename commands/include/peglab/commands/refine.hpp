#pragma once
// `peglab refine`: one episode refined over a ladder of physics steps on every chosen engine
// (the analysis is peglab/experiments/refine.hpp's), printed as tables and optionally CSV.

#include <cstdint>
#include <string>
#include <vector>

#include "peglab/experiments/refine.hpp"
#include "peglab/plugin/catalog.hpp"

namespace peglab {

struct RefineArgs {
  std::string task = "peg_insertion";
  std::vector<std::string> backends;  ///< empty: every built backend
  std::string policy = "pd";
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  std::vector<int> substeps = default_substep_ladder();
  double tolerance = 0.01;
  double perturb = 0.0;
  int samples = 0;
  int jobs = 0;  ///< 0: one per core
  std::string out;
};

/// `peglab refine`.
int run_refine(const Catalog& catalog, const RefineArgs& args);

}  // namespace peglab
