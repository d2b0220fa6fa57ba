// `peglab merge OUT DIR...`: the shards of one suite combined into one store (refusing
// shards of other suites, inputs or binaries), then the suite finished there.

#include <fmt/format.h>

#include <unistd.h>

#include <filesystem>
#include <set>

#include "peglab/core/errors.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/plugin/loader.hpp"
#include "peglab/study/store.hpp"
#include "peglab/study/suite.hpp"

namespace peglab {

namespace fs = std::filesystem;

namespace {

using Identity = std::vector<std::pair<std::string, std::string>>;

// What makes two stores parts of one suite: everything in meta but the shard's own marks
Identity identity(const ResultStore& store) {
  Identity kept;
  for (auto& [key, value] : store.all_meta()) {
    if (key == "shard" || key == "last_wall_seconds") continue;
    kept.emplace_back(key, value);
  }
  return kept;
}

// Each shard's store, checked: present, sound, named once, of one suite; `first` receives
// the suite's identity
std::vector<std::string> shard_stores(const MergeArgs& args, Identity& first) {
  std::vector<std::string> stores;
  std::set<std::string> seen;
  for (const std::string& dir : args.shards) {
    const fs::path path = fs::path(dir) / "results.sqlite";
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      throw InputError("shard '" + dir + "' holds no results.sqlite (made by `peglab suite " +
                       "--shard K/N --out " + dir + "`)");
    }
    // sqlite writes its -shm and -wal files beside a store even to read it: a read-only
    // folder is not a damaged store
    if (::access(dir.c_str(), W_OK) != 0) {
      throw InputError("shard '" + dir + "' is in a folder that cannot be written (read-only?): " +
                       "SQLite must write beside a store to read it; copy the folder somewhere " +
                       "writable and merge the copy");
    }
    ResultStore::check_resumable(path.string());
    if (!seen.insert(fs::weakly_canonical(path).string()).second) {
      throw InputError("shard '" + dir + "' is named twice");
    }
    const ResultStore shard(path.string());
    if (shard.meta("suite_file").empty()) {
      throw InputError("shard '" + dir + "' is not a peglab suite store (no suite_file in meta)");
    }
    Identity id = identity(shard);
    if (stores.empty()) {
      first = std::move(id);
    } else if (id != first) {
      std::string what = "its meta";
      for (const auto& [key, value] : first) {
        if (shard.meta(key) != value) {
          what = key;
          break;
        }
      }
      throw InputError(fmt::format(
          "shard '{}' is not a part of the same suite as '{}': its {} differs (another suite "
          "file, input, plugin or peglab version)",
          dir, args.shards.front(), what));
    }
    stores.push_back(path.string());
  }
  return stores;
}

// The shards' units into out/results.sqlite (made if needed; one of another suite refused)
void merge_into(const fs::path& out, const std::vector<std::string>& stores,
                const Identity& first) {
  std::error_code error;
  if (fs::exists(out, error) && !fs::is_directory(out, error)) {
    throw InputError("'" + out.string() + "' exists and is not a folder");
  }
  fs::create_directories(out, error);
  if (error) {
    throw InputError("'" + out.string() + "': cannot create the folder: " + error.message());
  }
  const fs::path merged_path = out / "results.sqlite";
  const FolderLock lock(out.string());
  const bool existed = fs::exists(merged_path);
  if (existed) ResultStore::check_resumable(merged_path.string());
  ResultStore merged(merged_path.string());
  if (existed && identity(merged) != first && !identity(merged).empty()) {
    throw InputError("'" + merged_path.string() +
                     "' holds the results of another suite: merge into another folder");
  }
  for (const auto& [key, value] : first) merged.set_meta(key, value);
  merged.set_meta("shard", "");
  for (const std::string& path : stores) {
    merged.merge_from(path);
    fmt::print("merged {}\n", path);
  }
}

// Refused before anything is opened: merging a shard into itself would rewrite its marks
void check_output_is_not_a_shard(const MergeArgs& args) {
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(fs::path(args.out), ec);
  for (const std::string& dir : args.shards) {
    if (!ec && fs::weakly_canonical(fs::path(dir), ec) == out) {
      throw InputError("the output folder '" + args.out + "' is one of the shards ('" + dir +
                       "'): merge into a new folder");
    }
  }
}

// --suite: the shards must be of that file (its content as parsed), checked before any write
void check_suite_option(const MergeArgs& args, const Identity& first) {
  if (args.suite_file.empty()) return;
  std::string recorded, recorded_path;
  for (const auto& [key, value] : first) {
    if (key == "suite_canonical") recorded = value;
    if (key == "suite_path") recorded_path = value;
  }
  if (!recorded.empty() && recorded != ExperimentFile::load(args.suite_file).canonical()) {
    throw InputError("the shards were made from another suite file than --suite '" +
                     args.suite_file + "' (they record '" + recorded_path +
                     "'): merge them with their own suite file");
  }
}

}  // namespace

int run_merge(Catalog& catalog, const MergeArgs& args) {
  if (args.shards.empty()) throw InputError("peglab merge: give at least one shard folder");
  check_output_is_not_a_shard(args);
  Identity first;
  const std::vector<std::string> stores = shard_stores(args, first);
  std::string suite_path = args.suite_file;
  for (const auto& [key, value] : first) {
    if (key == "suite_path" && suite_path.empty()) suite_path = value;
    // the plugins the shards ran with, by path (their digests are compared on resume)
    if (key.rfind("plugin ", 0) == 0) load_plugin(catalog, key.substr(7), "the shards' stores");
  }
  check_suite_option(args, first);
  merge_into(fs::path(args.out), stores, first);
  SuiteArgs finish;
  finish.file = suite_path;
  finish.out = args.out;
  finish.jobs = args.jobs;
  finish.resume = true;
  finish.plot_script = args.plot_script;
  finish.python = args.python;
  return run_suite(catalog, finish);
}

}  // namespace peglab
