#pragma once
// report.md of a suite: the parameters used, the tables, the figures, and the seed
// report's claims checked against the measurements, per engine.

#include <cstdint>
#include <string>
#include <vector>

#include "peglab/experiments/store.hpp"

namespace peglab {

struct ReportGroup {
  std::string name;    ///< [learning.<name>]
  std::string policy;  ///< dmp or linear_gaussian
  std::string experiment_path;
  std::vector<std::string> learners;
  std::vector<std::string> sets;  ///< changes of the experiment file for this group
};

struct ReportInputs {
  std::string suite_path;
  std::string suite_text;
  std::string description;
  std::vector<std::string> backends;
  std::vector<ReportGroup> groups;
  bool landscape = false;
  std::string landscape_text;
  std::vector<std::uint64_t> seeds;
  std::string figures_note;  ///< empty when the figures were made
  std::string figures_dir;   ///< where the PNGs are, to link those that exist
  double wall_seconds = 0.0;
  int jobs = 1;
};

void write_report(const ResultStore& store, const ReportInputs& inputs, const std::string& path);

}  // namespace peglab
