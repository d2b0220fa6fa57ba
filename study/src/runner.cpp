// `peglab suite`: load the suite, open the results folder (one writer, --resume checks),
// run phase 1 and phase 2 (threads, or MPI workers through the coordinator), then finish:
// CSVs, files, figures, report. Nothing here names a study.

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <thread>

#include "distributed_suite.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/core/thread_annotations.hpp"
#include "peglab/study/suite.hpp"
#include "suite_spec.hpp"

namespace peglab {
namespace suite_detail {

namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
extern "C" void request_stop(int) { g_stop.store(true); }

std::string clock_text(double seconds) {
  const long s = std::lround(seconds);
  return fmt::format("{:02}:{:02}", s / 60, s % 60);
}

void print_progress(long done, long total, const std::string& key, const std::string& phase,
                    std::chrono::steady_clock::time_point start, const std::string& where) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double remaining = elapsed / static_cast<double>(done) * static_cast<double>(total - done);
  // under MPI, rank 0's stdout is a pseudo-terminal of the launcher even when the job's
  // output goes to a file: one line per unit there
  if (where.empty() && isatty(STDOUT_FILENO) != 0) {
    fmt::print("\r[{}/{}] {} elapsed, ~{} remaining ({})   ", done, total, clock_text(elapsed),
               clock_text(remaining), phase);
  } else {
    fmt::print("[{}/{}] {} ({} elapsed{})\n", done, total, key, clock_text(elapsed), where);
  }
  std::fflush(stdout);  // a log file shows each finished unit as it finishes
}

namespace {

// PEGLAB_TEST_KILL_AFTER=N (tests only): SIGKILL this process after N commits, to check
// that --resume after a hard kill ends with every unit present once and the same results
long kill_after() {
  static const long n = [] {
    const char* v = std::getenv("PEGLAB_TEST_KILL_AFTER");
    return v ? std::atol(v) : 0L;
  }();
  return n;
}

struct Progress {
  long& done;
  long total;
  std::chrono::steady_clock::time_point start;
};

// Runs one unit and commits it; false if it was interrupted (nothing committed)
bool run_and_commit(PlannedUnit& u, ResultStore& store, std::mutex& commit, Progress& progress,
                    const std::string& phase) {
  static long committed_here = 0;
  const auto began = std::chrono::steady_clock::now();
  std::vector<StoreRows> rows = u.unit.run();
  if (g_stop.load() && rows.empty()) return false;  // interrupted inside the unit
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  std::lock_guard<std::mutex> lock(commit);
  store.commit_run(u.key(), u.unit.kind, rows, u.id, u.phase, seconds, u.unit.expected_cost);
  ++progress.done;
  if (kill_after() > 0 && ++committed_here >= kill_after()) {
    std::raise(SIGKILL);  // test hook: die as `kill -9` would, mid-suite
  }
  print_progress(progress.done, progress.total, u.key(), phase, progress.start, "");
  return true;
}

// Runs units in parallel, committing each as it finishes. Returns false if stopped.
bool run_units(std::vector<PlannedUnit>& units, ResultStore& store, int jobs,
               const std::string& phase, Progress progress) {
  std::mutex commit_mutex;
  std::exception_ptr failure;
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, units.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) {
                          if (g_stop.load()) return;
                          try {
                            if (!run_and_commit(units[i], store, commit_mutex, progress, phase)) {
                              return;
                            }
                          } catch (...) {
                            std::lock_guard<std::mutex> lock(commit_mutex);
                            if (!failure) failure = std::current_exception();
                            g_stop.store(true);
                            return;
                          }
                        }
                        tsan_release(&units);
                      });
  });
  tsan_acquire(&units);  // the join above, made visible to ThreadSanitizer
  if (isatty(STDOUT_FILENO) != 0) fmt::print("\n");
  if (failure) std::rethrow_exception(failure);
  return !g_stop.load();
}

// --resume may only finish what the same inputs started: the suite file and every input
// file its studies name, compared as parsed (comments and layout do not count), the
// plugins byte for byte, and the peglab version.
void check_same_inputs(const ResultStore& store, const SuiteSpec& spec, const std::string& out) {
  // the suite file whatever its path (the inputs below are compared by name): results of
  // another suite (`merge --suite B` of A's shards, `--resume` with B) are refused
  const std::string stored_suite = store.meta("suite_canonical");
  if (!stored_suite.empty() && stored_suite != spec.inputs.front().second) {
    throw InputError(fmt::format(
        "the results in '{}' were made from another suite file ('{}'), not from '{}': finish "
        "them with that file, or use another --out",
        out, store.meta("suite_path"), spec.path));
  }
  const std::string version = store.meta("peglab_version");
  if (!version.empty() && version != PEGLAB_VERSION) {
    throw InputError(
        fmt::format("the results in '{}' were made by peglab {}, this is {}: finish them with that "
                    "version, or use another --out",
                    out, version, PEGLAB_VERSION));
  }
  for (const auto& [name, canonical] : spec.inputs) {
    const std::string stored = store.meta("input " + name);
    if (!stored.empty() && stored != canonical) {
      throw InputError(fmt::format(
          "{} changed since the results in '{}' were made from it: resume with the same "
          "inputs, or use another --out",
          name, out));
    }
  }
  std::set<std::pair<std::string, std::string>> stored_plugins, plugins;
  for (const auto& row : store.query("SELECT key, value FROM meta WHERE key LIKE 'plugin %'")) {
    stored_plugins.emplace(row[0].substr(7), row[1]);
  }
  for (const PluginRecord& p : spec.plugins) plugins.emplace(p.path, p.sha256);
  if (plugins != stored_plugins) {
    const auto describe = [](const auto& set) {
      std::string text;
      for (const auto& [path, sha] : set)
        text += fmt::format("{}{} (sha256 {})", text.empty() ? "" : ", ", path, sha.substr(0, 12));
      return text.empty() ? std::string("none") : text;
    };
    throw InputError(fmt::format(
        "the results in '{}' were made with the plugins {}; this run has {}: resume with the "
        "same plugins, or use another --out",
        out, describe(stored_plugins), describe(plugins)));
  }
}

// The results folder, made and locked; the store opened (a fresh one, or a resumable one
// made from the same inputs and shard), its meta written
std::unique_ptr<ResultStore> open_store(const SuiteArgs& args, const SuiteSpec& spec,
                                        const std::string& shard) {
  const fs::path out(args.out);
  const fs::path store_path = out / "results.sqlite";
  if (fs::exists(store_path) && !args.resume) {
    throw InputError("'" + store_path.string() +
                     "' already holds results: use --resume to finish them, or another --out");
  }
  if (args.resume) ResultStore::check_resumable(store_path.string());
  auto store = std::make_unique<ResultStore>(store_path.string());
  if (args.resume) check_same_inputs(*store, spec, out.string());
  if (args.resume && store->meta("shard") != shard) {
    throw InputError(fmt::format(
        "the results in '{}' are {}; this run is {}: resume with the same --shard, or merge",
        out.string(),
        store->meta("shard").empty() ? "a whole suite" : "shard " + store->meta("shard"),
        shard.empty() ? "a whole suite" : "shard " + shard));
  }
  store->declare(spec.tables);
  store->set_meta("shard", shard);
  store->set_meta("suite_file", spec.text);
  store->set_meta("suite_path", spec.path);
  store->set_meta("suite_canonical", spec.inputs.front().second);  // the suite file, as parsed
  for (const auto& [name, canonical] : spec.inputs) store->set_meta("input " + name, canonical);
  store->set_meta("peglab_version", PEGLAB_VERSION);
  for (const PluginRecord& p : spec.plugins) store->set_meta("plugin " + p.path, p.sha256);
  return store;
}

void make_folder(const std::string& folder) {
  const fs::path out(folder);
  std::error_code error;
  if (fs::exists(out, error) && !fs::is_directory(out, error)) {
    throw InputError("--out '" + out.string() + "' exists and is not a folder");
  }
  fs::create_directories(out, error);
  if (error) {
    throw InputError("--out '" + out.string() + "': cannot create the folder: " + error.message());
  }
}

// The K-th of N shares of phase 1: the i-th unit in the suite's order goes to shard
// i mod N + 1, the same units whatever was finished before
std::vector<PlannedUnit> share_of(std::vector<PlannedUnit> units, int index, int count) {
  std::vector<PlannedUnit> share;
  for (std::size_t i = 0; i < units.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(count)) + 1 == index) {
      share.push_back(std::move(units[i]));
    }
  }
  return share;
}

int print_plan(const SuiteSpec& spec) {
  fmt::print("key,kind,unit_id,expected_cost\n");
  for (const PlannedUnit& u : plan_independent(spec)) {
    fmt::print("{},{},{},{}\n", u.key(), u.unit.kind, u.id, u.unit.expected_cost);
  }
  fmt::print(stderr, "{}: and {} units built from these units' results (phase 2)\n", spec.path,
             dependent_count(spec));
  return 0;
}

int print_check(const SuiteSpec& spec, const std::string& file) {
  std::string studies;
  for (const auto& [name, study] : spec.context->studies()) {
    studies += (studies.empty() ? "" : ", ") + name;
  }
  fmt::print("{}: ok (studies: {}; {} backends, {} seeds)\n", file,
             studies.empty() ? "none" : studies, spec.context->backends().size(),
             spec.context->seeds().size());
  return 0;
}

}  // namespace

}  // namespace suite_detail

using namespace suite_detail;

namespace {

struct Phases {
  bool complete = false;
  long done = 0, total = 0;
  double seconds = 0.0;
  std::string where;
};

// Both phases (phase 1 only for a shard), committing every unit as it finishes
Phases run_phases(const SuiteArgs& args, const SuiteSpec& spec, ResultStore& store,
                  Coordinator* workers, int jobs) {
  const std::set<std::string> finished = store.finished();
  std::vector<PlannedUnit> phase1 = plan_independent(spec);
  const bool sharded = args.shard_count > 0;
  if (sharded) phase1 = share_of(std::move(phase1), args.shard_index, args.shard_count);
  Phases p;
  p.total = static_cast<long>(phase1.size()) + (sharded ? 0 : dependent_count(spec));
  p.done = static_cast<long>(finished.size());
  std::erase_if(phase1, [&](const PlannedUnit& u) { return finished.count(u.key()) > 0; });
  p.where = workers ? fmt::format("{} worker processes (MPI)", workers->size() - 1)
                    : fmt::format("{} thread(s)", jobs);
  fmt::print("suite {}: {} units, {} already finished, {}; results in {}\n", spec.path, p.total,
             p.done, p.where, args.out);
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  const auto execute = [&](std::vector<PlannedUnit>& units, const std::string& phase) {
    return workers ? workers->run(units, store, phase, p.done, p.total, start)
                   : run_units(units, store, jobs, phase, {p.done, p.total, start});
  };
  p.complete = execute(phase1, "phase 1: independent units");
  if (p.complete && !sharded) {
    std::vector<PlannedUnit> phase2 = plan_dependent(spec, store, finished);
    if (workers) workers->next_phase(store);
    p.complete = execute(phase2, "phase 2: units built on phase 1");
  }
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return p;
}

}  // namespace

void stop_suite_workers(Messenger& messenger) { stop_workers(messenger); }
void arm_suite_workers() { arm_stop_workers(); }

int run_suite(const Catalog& catalog, const SuiteArgs& args) {
  Messenger* messenger = args.messenger;
  const bool distributed = messenger != nullptr && messenger->size() > 1;
  if (distributed && messenger->rank() != 0) return serve_suite(catalog, args, *messenger);
  // made first, so that any error below also tells the workers to end
  const std::unique_ptr<Coordinator> workers =
      distributed ? std::make_unique<Coordinator>(*messenger) : nullptr;
  const SuiteSpec spec = load_suite(catalog, args.file);  // every input error before any unit
  if (workers && !args.check && !args.plan) workers->start(suite_digest(spec));  // their inputs too
  if (args.plan) return print_plan(spec);
  if (args.check) return print_check(spec, args.file);
  make_folder(args.out);
  const FolderLock lock(args.out);  // before anything is read or written there
  const std::string shard =
      args.shard_count > 0 ? fmt::format("{}/{}", args.shard_index, args.shard_count) : "";
  const std::unique_ptr<ResultStore> store = open_store(args, spec, shard);
  const int jobs = args.jobs > 0
                       ? args.jobs
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  g_stop.store(false);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  const Phases p = run_phases(args, spec, *store, workers.get(), jobs);
  if (workers) workers->release();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const std::string store_path = (fs::path(args.out) / "results.sqlite").string();
  if (!p.complete) {
    fmt::print("interrupted: {} of {} units finished and kept in {}; rerun with --resume\n", p.done,
               p.total, store_path);
    return 1;
  }
  if (!shard.empty()) {
    fmt::print(
        "shard {} finished: its units are in {}; combine the shards with `peglab merge OUT "
        "DIR_1 ... DIR_{}`\n",
        shard, store_path, args.shard_count);
    return 0;
  }
  store->set_meta("last_wall_seconds", fmt::format("{:.1f}", p.seconds));
  finish_suite(spec, *store, args.out, {args.python, args.plot_script, p.seconds, p.where});
  fmt::print("report: {}\n", (fs::path(args.out) / "report.md").string());
  return 0;
}

}  // namespace peglab
