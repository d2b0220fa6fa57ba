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
  int substeps = 0;               ///< its physics substeps per control step
  std::string task;               ///< its task's name
  std::string body;               ///< its task's controlled body's name, for the wording
};

/// The suite's refinement study, as the report needs it (empty when there is none).
struct ReportRefinement {
  bool enabled = false;
  std::string experiment_path;
  std::vector<int> ladder;  ///< substeps of the refined points
  std::size_t points = 0;
  double tolerance = 0.0;
  double perturbation = 0.0;
  int samples = 0;
  int production_substeps = 0;  ///< the landscape experiment's own step
  int reference_substeps = 0;
  std::vector<int> landscape_substeps;  ///< every step of the value grid, its own included
  int probe_samples = 0;
  double control_period = 0.0;
  double clearance = 0.0;  ///< the task's, 0 if it declares none
};

/// A suite's disturbance study: its table name (also of its csv and figure), what the
/// disturbances are, and whether they are execution noise (the stability claim)
struct ReportDisturbance {
  std::string table;
  std::string text;
  bool noise = false;
};

struct ReportInputs {
  std::string suite_path;
  std::string player;  ///< the rollout player of the learned insertions, relative; "" none
  std::string suite_text;
  std::string description;
  std::vector<std::string> backends;
  std::vector<ReportGroup> groups;
  bool landscape = false;
  std::string landscape_text;
  std::string landscape_body;  ///< the landscape task's controlled body, for the wording
  std::vector<std::uint64_t> seeds;
  std::vector<std::pair<std::string, std::string>> plugins;  ///< (path, sha256) of each loaded
  ReportRefinement refinement;
  bool sensitivity = false;  ///< the suite has [sensitivity] (learning from each initial θ)
  bool dimensions = false;   ///< the suite has [dimensions] (bases and learned DOFs)
  std::vector<ReportDisturbance> disturbances;  ///< [robustness] and [stability], in that order
  std::string figures_note;                     ///< empty when the figures were made
  std::string figures_dir;                      ///< where the PNGs are, to link those that exist
  double wall_seconds = 0.0;
  std::string parallelism = "1 thread(s)";  ///< what ran the units: "2 thread(s)", MPI workers
};

void write_report(const ResultStore& store, const ReportInputs& inputs, const std::string& path);

/// The rows of a disturbance table ([robustness], [stability]) with one more column,
/// `same_policy_as`: the smallest seed of the same group, engine and learner whose learned
/// θ is bit-identical (the row's own seed when no smaller one is). A noise-free learner
/// (FD) learns one policy for every seed, and under common random numbers its repeats
/// give the same rows: the report and the figure count a policy once (`seed =
/// same_policy_as`), since repeats are not independent trials.
std::string disturbance_rows_query(const std::string& table);

}  // namespace peglab
