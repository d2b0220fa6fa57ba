#pragma once
// `peglab robustness EXPERIMENT`: how a policy stands outside pushes: the experiment file's
// [disturbance] (peglab/experiments/disturbances.hpp) applied to noise-free rollouts of its
// policy at theta (the file's, or --theta) on every engine; per magnitude the success rate
// with its Wilson 95% interval, and the magnitude at which it falls to 50%.

#include <string>
#include <vector>

#include "peglab/plugin/catalog.hpp"

namespace peglab {

struct RobustnessArgs {
  std::string experiment;
  std::vector<std::string> backends;  ///< empty: every built backend
  std::vector<double> theta;          ///< empty: the experiment's initial theta
  std::vector<std::string> sets;      ///< "table.key=value" of the file
  std::string out;                    ///< CSV, "" for none
  bool check = false;
};

int run_robustness(const Catalog& catalog, const RobustnessArgs& args);

}  // namespace peglab
