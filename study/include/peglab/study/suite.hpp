#pragma once
// `peglab suite`: every unit of work the studies of a suite file ask for (peglab/study/
// study.hpp; `peglab list` shows the studies and their tables' keys), committed one by one
// to DIR/results.sqlite, then each study's CSV exports, figures and report part in
// DIR/report.md. See experiments/seed_reproduction.toml for the format.

#include <string>
#include <vector>

#include "peglab/plugin/catalog.hpp"

namespace peglab {

class Messenger;

struct SuiteArgs {
  std::string file;  ///< the suite file (TOML)
  std::string out = "results/suite";
  int jobs = 0;             ///< runs in parallel; 0: one per core
  bool resume = false;      ///< keep the finished runs in DIR and do the rest
  std::string plot_script;  ///< the figure driver; default: peglab's study/figures/plot_suite.py
  std::string python = "/usr/bin/python3";
  bool check = false;  ///< only check the suite file and every input it names, run nothing
  /// only print phase 1's units (key, kind, unit_id, expected_cost) as CSV, run nothing
  bool plan = false;
  /// --shard K/N (1 <= K <= N): run only the K-th of N shares of the independent units
  /// (phase 1: the i-th in the suite's order goes to shard i mod N + 1), and no exports or
  /// report; `peglab merge` combines the shards and runs what depends on their results
  /// (phase 2). 0/0: no sharding.
  int shard_index = 0;
  int shard_count = 0;
  /// Set when started by an MPI launcher with more than one process: rank 0 coordinates
  /// (the only writer of DIR, handing out units largest first), every other rank runs
  /// `jobs` units at a time (default 1) and sends the rows back. Results and CSVs are
  /// those of a one-process run, byte for byte.
  Messenger* messenger = nullptr;
  /// A worker that failed before the suite was loaded (a plugin): sent to rank 0.
  std::string worker_failure;
  bool worker_failure_is_input = false;
};

int run_suite(const Catalog& catalog, const SuiteArgs& args);

/// Under an MPI launcher, rank 0 tells every worker to end: once per run, also when the
/// run failed before the suite was loaded (a plugin, a bad option). arm_suite_workers()
/// begins a run.
void stop_suite_workers(Messenger& messenger);
void arm_suite_workers();

/// `peglab merge OUT DIR...`: the shards' stores (from `suite --shard K/N --out DIR`)
/// combined into OUT/results.sqlite, then the suite finished there as by `--resume`: the
/// units no shard made, phase 2, CSV exports, figures, report.
struct MergeArgs {
  std::string out;
  std::vector<std::string> shards;  ///< folders, each with a results.sqlite
  std::string suite_file;           ///< default: the path the shards recorded
  int jobs = 0;
  std::string plot_script;
  std::string python = "/usr/bin/python3";
};

/// Refuses (InputError, exit 2, naming the folder) a shard that is missing or damaged,
/// made from another suite file, other inputs, plugins or peglab version than the first,
/// or holding a result that differs from another shard's for the same run. Merging the
/// same shards again into OUT changes nothing.
int run_merge(Catalog& catalog, const MergeArgs& args);

}  // namespace peglab
