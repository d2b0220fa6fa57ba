#pragma once
// Inside the suite runner (not installed): a suite file as loaded, and its units of work —
// shared by the in-process runner (suite.cpp) and the coordinator and workers that run a
// suite over several processes (distributed_suite.cpp).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "peglab/experiments/catalog.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/experiments/learning.hpp"
#include "peglab/experiments/refine.hpp"
#include "peglab/experiments/robustness.hpp"
#include "peglab/experiments/store.hpp"

namespace peglab::suite_detail {

struct LearningGroup {
  std::string name;             ///< [learning.<name>]
  std::string experiment_path;  ///< resolved against the suite file's folder
  std::vector<std::string> learners;
  std::vector<std::string> sets;  ///< "table.key=value" applied to the experiment file
  std::shared_ptr<ExperimentFile> experiment;
  LearningProblem base;  ///< as the experiment file says, before backend/learner/seed
};

struct LandscapeSpec {
  bool enabled = false;
  std::string experiment_path;
  std::shared_ptr<ExperimentFile> experiment;
  LearningProblem base;
  double y_min = -2.0, y_max = 4.0, theta_min = -2.0, theta_max = 2.0;
  double granularity = 0.2;        ///< value-function grid (Table 1)
  double arrow_granularity = 0.5;  ///< arrow roots
  int arrow_rollouts = 30;         ///< rollouts per arrow (Figs. 2-4)
  double arrow_variance = 0.001;   ///< erratum 3: arrows need noise; Fig. 5's value
  std::vector<std::string> arrow_learners{"fd", "reinforce", "pi2"};
};

// The refinement study of a suite: episodes refined over a ladder of physics steps on
// every engine (refine.hpp), and the landscape, the transfer and the learned policies
// rerun at a finer reference step.
struct RefinementSpec {
  bool enabled = false;
  std::string experiment_path;
  std::shared_ptr<ExperimentFile> experiment;
  LearningProblem base;
  RefinementSettings settings;
  std::vector<Eigen::VectorXd> points;  ///< parameter vectors of the experiment's policy
  int reference_substeps = 0;           ///< the finer step the landscape and transfer rerun at
  std::vector<int> landscape_substeps;  ///< every step the value grid is run at besides its own
  int probe_samples = 0;                ///< perturbed reruns of landscape points near a change
};

// [robustness] (pushes, or any disturbance) or [stability] (execution noise): the learned
// policies of these groups rerun under these disturbances
struct DisturbanceStudy {
  std::string table;  ///< "robustness" or "stability": file table, store table, keys, csv, png
  std::vector<std::string> groups;
  DisturbanceSpec pushes;
  bool covers(const std::string& group) const {
    return std::find(groups.begin(), groups.end(), group) != groups.end();
  }
};

// What a study that reruns learning groups ([sensitivity], [dimensions]) may narrow: its
// own learners, seeds and budget, so that a suite can afford it beside the groups' runs
struct RerunSettings {
  std::vector<std::string> learners;  ///< empty: the group's
  std::vector<std::uint64_t> seeds;   ///< empty: the suite's
  int max_iterations = 0;             ///< 0: the group's
  const std::vector<std::string>& learners_of(const LearningGroup& g) const {
    return learners.empty() ? g.learners : learners;
  }
};

// One cell of [dimensions]: the group's problem with `bases` basis functions per learned
// DOF and these learned DOFs (the group's file reloaded, its sets and the cell's applied)
struct DimensionCell {
  int bases = 1;
  std::vector<std::string> dofs;  ///< DOF names as in learned_dofs
  LearningGroup group;            ///< name and learners as the [dimensions] group runs them
};

struct SuiteSpec {
  std::string path;
  std::string text;  ///< the file's bytes, kept in the store: --resume must match them
  std::string description;
  std::vector<std::string> backends;
  std::vector<std::uint64_t> seeds;
  std::vector<LearningGroup> groups;
  LandscapeSpec landscape;
  RefinementSpec refinement;
  int filmstrip_frames = 8;
  std::string filmstrip_group;  ///< learning group whose learned policy is drawn
  /// every input that determines results, as (what it is, its canonical text): the suite
  /// file, and each experiment file as a group, the landscape or the refinement uses it
  std::vector<std::pair<std::string, std::string>> inputs;
  /// every plugin the catalog loaded (--plugin, PEGLAB_PLUGIN_PATH, files' plugins keys)
  std::vector<PluginRecord> plugins;
  /// [robustness] and [stability]: learned policies under disturbances, in that order
  std::vector<DisturbanceStudy> disturbance_studies;
  /// [sensitivity]: the learning runs of these groups again from each initial theta
  bool sensitivity = false;
  std::vector<std::string> sensitivity_groups;
  std::vector<Eigen::VectorXd> initial_points;
  RerunSettings sensitivity_runs;
  /// [dimensions]: a DMP group's learning runs again per (bases, learned DOFs) cell (none
  /// without the table: it always has at least one)
  std::vector<DimensionCell> dimension_cells;
  RerunSettings dimension_runs;  ///< seeds and budget (the cells hold the learners)
};

/// One independent piece of a suite: its result rows are committed in one transaction.
struct Unit {
  std::string key;
  std::string kind;
  /// SHA-256 of everything that determines the result: the suite's inputs (suite_digest)
  /// and the key. Where, when and in which order it ran do not enter it.
  std::string id;
  /// Physics steps it is expected to take (an upper bound for a learning run, which may
  /// stop at its first success): the coordinator hands out the largest first.
  double expected_cost = 0.0;
  std::function<std::vector<StoreRows>()> run;  ///< empty result + g_stop: interrupted
};

/// Set by SIGINT/SIGTERM (and by a failed unit): units return early, empty.
extern std::atomic<bool> g_stop;
extern "C" void request_stop(int);

/// The suite file and every input it names, checked (InputError naming file, line, key).
SuiteSpec load_suite(const Catalog& catalog, const std::string& path);
/// SHA-256 of the suite's inputs (canonical texts), plugins and the peglab version.
std::string suite_digest(const SuiteSpec& spec);
/// Phase 1, the runs that need no other run's result (learning runs, refinement points,
/// value grids, arrows), in the suite's order, with ids.
std::vector<Unit> plan_independent(const Catalog& catalog, const SuiteSpec& spec);
/// Phase 2, built from phase 1's results in store (transfer, filmstrip, robustness,
/// probes), leaving out the keys in finished.
std::vector<Unit> plan_dependent(const Catalog& catalog, const SuiteSpec& spec,
                                 const ResultStore& store, const std::set<std::string>& finished);
/// How many phase-2 units the suite has in all.
long dependent_count(const SuiteSpec& spec);
/// mm:ss
std::string clock_text(double seconds);
/// The progress line after a commit: "[done/total] key (mm:ss elapsed<where>)" in a log,
/// a rewritten line with the remaining time on a terminal.
void print_progress(long done, long total, const std::string& key, const std::string& phase,
                    std::chrono::steady_clock::time_point start, const std::string& where);

}  // namespace peglab::suite_detail
