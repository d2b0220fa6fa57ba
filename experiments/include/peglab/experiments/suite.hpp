#pragma once
// `peglab suite`: every run a suite file asks for (learning runs over backends x
// learners x seeds, value-function grids, update arrows, transfer between engines, a
// filmstrip), committed one by one to DIR/results.sqlite, then CSV exports, figures and
// DIR/report.md. See experiments/seed_reproduction.toml for the format.

#include <string>

#include "peglab/plugin/catalog.hpp"

namespace peglab {

struct SuiteArgs {
  std::string file;  ///< the suite file (TOML)
  std::string out = "results/suite";
  int jobs = 0;             ///< runs in parallel; 0: one per core
  bool resume = false;      ///< keep the finished runs in DIR and do the rest
  std::string plot_script;  ///< default: plots/plot_suite.py beside the suite file
  std::string python = "/usr/bin/python3";
  bool check = false;  ///< only check the suite file and every input it names, run nothing
};

int run_suite(const Catalog& catalog, const SuiteArgs& args);

}  // namespace peglab
