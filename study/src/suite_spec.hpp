#pragma once
// Inside the suite runner (not installed): a suite file as loaded (its studies), and its
// units of work with ids — shared by the in-process runner (runner.cpp), merge
// (merge.cpp), and the coordinator and workers that run a suite over several processes
// (distributed_suite.cpp). Nothing here names a study.

#include <atomic>
#include <chrono>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "peglab/plugin/catalog.hpp"
#include "peglab/study/store.hpp"
#include "peglab/study/study.hpp"

namespace peglab::suite_detail {

/// A unit as the runner schedules it: its id and phase set by the plan.
struct PlannedUnit {
  Unit unit;
  /// SHA-256 of everything that determines the result: the suite's inputs (suite_digest)
  /// and the key. Where, when and in which order it ran do not enter it.
  std::string id;
  int phase = 1;
  const std::string& key() const { return unit.key; }
};

struct SuiteSpec {
  std::string path;
  std::string text;  ///< the file's bytes, kept in the store: --resume must match them
  std::string description;
  std::shared_ptr<SuiteContext> context;  ///< owns the studies, in order
  /// every input that determines results, as (what it is, its canonical text): the suite
  /// file, then each study's input files
  std::vector<std::pair<std::string, std::string>> inputs;
  std::vector<StudyInput> files;  ///< the studies' input files, each once (the appendix)
  /// every plugin the catalog loaded (--plugin, PEGLAB_PLUGIN_PATH, files' plugins keys)
  std::vector<PluginRecord> plugins;
  std::vector<TableSpec> tables;  ///< every table the studies declare
};

/// Set by SIGINT/SIGTERM (and by a failed unit): units return early, empty.
extern std::atomic<bool> g_stop;
extern "C" void request_stop(int);

/// The suite file and every study it asks for, loaded and checked (InputError naming
/// file, line, key); a table no study knows is refused listing the studies.
SuiteSpec load_suite(const Catalog& catalog, const std::string& path);
/// SHA-256 of the suite's inputs (canonical texts), plugins and the peglab version.
std::string suite_digest(const SuiteSpec& spec);
/// Phase 1: every study's independent units, in the suite's order, with ids.
std::vector<PlannedUnit> plan_independent(const SuiteSpec& spec);
/// Phase 2, built from phase 1's results in store, leaving out the keys in finished.
std::vector<PlannedUnit> plan_dependent(const SuiteSpec& spec, const ResultStore& store,
                                        const std::set<std::string>& finished);
/// How many phase-2 units the suite has in all.
long dependent_count(const SuiteSpec& spec);
/// mm:ss
std::string clock_text(double seconds);
/// The progress line after a commit: "[done/total] key (mm:ss elapsed<where>)" in a log,
/// a rewritten line with the remaining time on a terminal.
void print_progress(long done, long total, const std::string& key, const std::string& phase,
                    std::chrono::steady_clock::time_point start, const std::string& where);

/// The suite's CSVs, files, figures and report.md into out (after both phases).
struct FinishInputs {
  std::string python;
  std::string plot_script;
  double wall_seconds = 0.0;
  std::string parallelism;  ///< what ran the units: "2 thread(s)", "3 worker processes (MPI)"
};
void finish_suite(const SuiteSpec& spec, const ResultStore& store, const std::string& out,
                  const FinishInputs& inputs);

/// The figures of every study (figures.toml beside the CSVs, then the driver script run
/// on it); returns what the report must say when they were not made ("" when made).
std::string make_figures(const SuiteSpec& spec, const ResultStore& store, const std::string& out,
                         const FinishInputs& inputs);

/// report.md: the header, each study's part, the claims, the appendix.
void write_report(const SuiteSpec& spec, const ResultStore& store, const std::string& out,
                  const FinishInputs& inputs, const std::string& figures_note);

}  // namespace peglab::suite_detail
