#pragma once
// `peglab learn`: one learning run described by an experiment file. The loop
// ask -> rollouts -> tell -> noise-free evaluation is written out once, in learn.cpp.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "peglab/plugin/catalog.hpp"

namespace peglab {

struct LearnArgs {
  std::string experiment;              ///< path of the TOML file
  std::optional<std::string> backend;  ///< overrides [experiment] backend
  std::optional<std::string> learner;  ///< overrides [experiment] learner
  std::optional<std::uint64_t> seed;   ///< overrides [experiment] seed
  std::optional<int> jobs;             ///< threads for a batch's rollouts
  std::vector<std::string> sets;       ///< "table.key=value" overrides of the file
  std::string out = "results/learn";   ///< directory for learn.csv
  bool check = false;                  ///< only check the file and --out, run nothing
};

int run_learn(const Catalog& catalog, const LearnArgs& args);

}  // namespace peglab
