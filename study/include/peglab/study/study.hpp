#pragma once
// A study: one part of a suite, a unit of its own. It reads its table of the suite file,
// plans its units of work, declares the tables its units write, exports its CSVs, names its
// figures (drawn by its own Python module on shared conventions, study/figures/) and writes
// its part of the report, with its claims. The suite runner, the store, shards, merge and
// the MPI coordinator know studies only through this interface; the built-in ones live in
// studies/<name>/, a plugin adds one with catalog.studies.add(entry).
//
// The life of a study in a suite run (study/src/runner.cpp):
//   load      StudyEntry::load(context): nullptr when the suite file does not ask for it;
//             every input error here (file, line, key), before any work;
//   phase 1   plan_independent(): units that need no other unit's result;
//   phase 2   plan_dependent(store): units built from phase 1's results (every one of them,
//             finished or not: the runner leaves out the finished);
//   exports   export_csv(store, csv dir), then write_files(store, out dir);
//   figures   figures(): what its module draws from the CSVs;
//   report    report(store, writer): its section(s), figures embedded where they belong,
//             claims collected by the writer into the report's claims section.

#include <atomic>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "peglab/core/errors.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/plugin/catalog.hpp"
#include "peglab/study/report.hpp"
#include "peglab/study/store.hpp"

namespace peglab {

/// One independent piece of a suite: its result rows are committed in one transaction.
struct Unit {
  std::string key;   ///< unique in the suite, e.g. "learn/dmp/box2d/pi2/1"
  std::string kind;  ///< what it is, for progress and scheduling, e.g. "learning"
  /// Physics steps it is expected to take (an upper bound for a learning run, which may
  /// stop at its first success): the MPI coordinator hands out the largest first.
  double expected_cost = 0.0;
  /// Its rows; an empty result while the suite is being stopped means interrupted.
  std::function<std::vector<StoreRows>()> run;
};

/// A figure a study's module draws: function(csv_dir, figures_dir, *args) in the module,
/// writing figures_dir/file.
struct FigureSpec {
  std::string file;      ///< e.g. "fig5_dmp.png"
  std::string function;  ///< in the study's figures module
  std::vector<std::string> args;
  std::string caption;  ///< shown under it if the report part does not place it itself
};

/// An input file a study's results depend on besides the suite file, as recorded in the
/// store (--resume refuses a changed one) and shown in the report's appendix.
struct StudyInput {
  std::string path;
  std::string canonical;  ///< its content as parsed (ExperimentFile::canonical)
  std::string used_by;    ///< e.g. "[learning.dmp]", "[landscape]"
};

class Study {
 public:
  virtual ~Study() = default;
  /// The tables its units write.
  virtual std::vector<TableSpec> tables() const { return {}; }
  /// Files its results depend on besides the suite file.
  virtual std::vector<StudyInput> inputs() const { return {}; }
  virtual std::vector<Unit> plan_independent() const { return {}; }
  virtual std::vector<Unit> plan_dependent(const ResultStore& store) const {
    (void)store;
    return {};
  }
  /// How many units plan_dependent will give (known before phase 1 ran), for progress.
  virtual long dependent_count() const { return 0; }
  /// Its CSV files, from the store, into csv_dir.
  virtual void export_csv(const ResultStore& store, const std::filesystem::path& csv_dir) const {
    (void)store;
    (void)csv_dir;
  }
  /// Other files of the results folder (e.g. a rollout player), into out_dir.
  virtual void write_files(const ResultStore& store, const std::filesystem::path& out_dir) const {
    (void)store;
    (void)out_dir;
  }
  /// The figures its module draws.
  virtual std::vector<FigureSpec> figures(const ResultStore& store) const {
    (void)store;
    return {};
  }
  /// Its part of report.md.
  virtual void report(const ResultStore& store, ReportWriter& out) const = 0;
};

/// What a study is loaded from: the suite file, its [suite] settings, the catalog and the
/// studies loaded before it (in StudyEntry::order). It outlives every study it loaded.
class SuiteContext {
 public:
  SuiteContext(const Catalog& catalog, std::shared_ptr<const ExperimentFile> suite_file,
               std::vector<std::string> backends, std::vector<std::uint64_t> seeds);

  const Catalog& catalog() const { return catalog_; }
  /// The suite file, parsed.
  const ExperimentFile& file() const { return *file_; }
  /// The folder of the suite file: an experiment path in it is relative to that folder.
  std::filesystem::path folder() const;
  /// [suite] backends and seeds.
  const std::vector<std::string>& backends() const { return backends_; }
  const std::vector<std::uint64_t>& seeds() const { return seeds_; }

  /// The experiment file a table's `experiment` key names (resolved against the suite
  /// file's folder into `resolved`); InputError naming the table without the key.
  std::shared_ptr<ExperimentFile> experiment(const std::string& table, std::string& resolved) const;

  /// A study of this suite by its entry's name, or null when the suite does not have it
  /// (or it is of another type). During a study's load only the studies loaded before it
  /// are there; at plan and report time, all.
  template <class T>
  const T* find(std::string_view name) const {
    for (const auto& [entry_name, study] : studies_) {
      if (entry_name == name) return dynamic_cast<const T*>(study.get());
    }
    return nullptr;
  }
  /// The suite's studies in order, with their entries' names.
  const std::vector<std::pair<std::string, std::unique_ptr<Study>>>& studies() const {
    return studies_;
  }
  void add(std::string name, std::unique_ptr<Study> study);

 private:
  const Catalog& catalog_;
  std::shared_ptr<const ExperimentFile> file_;
  std::vector<std::string> backends_;
  std::vector<std::uint64_t> seeds_;
  std::vector<std::pair<std::string, std::unique_ptr<Study>>> studies_;
};

/// A value as text, for messages.
inline std::string to_text(const std::string& s) { return s; }
inline std::string to_text(std::uint64_t v) { return std::to_string(v); }
inline std::string to_text(std::int64_t v) { return std::to_string(v); }
/// shortest round-trip form
inline std::string to_text(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

/// Set by SIGINT/SIGTERM (and by a failed unit): a unit returns early, empty, when it sees
/// it; a long unit checks it between its episodes.
bool stop_requested();
/// The same flag, for loops that poll one (run_learning's `stop`).
const std::atomic<bool>& suite_stop_flag();

/// Physics steps of one episode of a task at `substeps` per control step (0: its own): the
/// unit of Unit::expected_cost.
double episode_cost(const Task& task, int substeps = 0);

/// A list of names or numbers given twice would run (and store) the same unit twice:
/// InputError at the key's line.
template <class T>
void require_unique(const ExperimentFile& file, const std::string& table, const std::string& key,
                    const std::vector<T>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (values[i] == values[j]) {
        throw InputError(file.where(table, key) + "'" + key + "' lists " + to_text(values[i]) +
                         " twice");
      }
    }
  }
}

/// Numbers for a suite table's keys read through a ParamSet of specs: each key given as a
/// single number is set (range-checked, errors at its line); keys of other kinds are left
/// to the caller (arrays, strings).
ParamSet read_numbers(const ExperimentFile& file, const std::string& table,
                      std::vector<ParamSpec> specs);

/// Where a built-in study's figure module is: the installed peglab's share/peglab/figures
/// when this executable is an installed one, else the study's source folder.
std::string builtin_figures_dir(const std::string& source_dir);

/// "a;b;c" of a parameter vector (round-trip doubles), and back.
std::string join_theta(const Eigen::VectorXd& theta);
Eigen::VectorXd split_theta(const std::string& text);

}  // namespace peglab
