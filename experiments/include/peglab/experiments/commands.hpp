#pragma once
// The `peglab` command line and the commands behind it, callable as a library: a program
// with its own Catalog (builtin_catalog() plus its own entries) gets the stock CLI with
// run_cli(argc, argv, catalog), or calls one command directly.

#include <cstdint>
#include <string>
#include <vector>

#include "peglab/plugin/catalog.hpp"

namespace peglab {

class Messenger;

/// `peglab rollout`: one episode, its outcome printed, the trajectory optionally as CSV.
struct RolloutArgs {
  std::string task = "peg_insertion";
  std::string backend = "box2d";
  std::string policy = "pd";
  std::vector<std::string> sets;  ///< "key=value" (task), "policy.key=value", "<backend>.key=value"
  std::string out;                ///< CSV path, "" for none
  std::uint64_t seed = 0;
};

/// `peglab compare`: the same episode on several backends, side by side.
struct CompareArgs {
  std::string task = "peg_insertion";
  std::vector<std::string> backends;  ///< empty: every built backend
  std::string policy = "pd";
  std::vector<std::string> sets;
  std::string out;
  std::uint64_t seed = 0;
  int repeats = 3;  ///< runs per backend for the wall time
};

/// `peglab list`: every entry of the catalog with its origin, and the loaded plugins.
void print_list(const Catalog& catalog, bool with_params);
int run_rollout(const Catalog& catalog, const RolloutArgs& args);
int run_compare(const Catalog& catalog, const CompareArgs& args);

/// The `peglab` command line over catalog. Before the command runs, the plugins named by
/// --plugin, PEGLAB_PLUGIN_PATH and the experiment or suite file's plugins keys are
/// loaded into catalog. Returns the process exit status: 0 success, 1 a failure while
/// running, 2 bad usage or bad input (InputError).
/// messenger: set when an MPI launcher started this process (peglab::mpi's
/// open_mpi_if_launched); then `suite` runs as coordinator (rank 0) and workers, and any
/// other command is refused (exit 2).
int run_cli(int argc, char** argv, Catalog& catalog, Messenger* messenger = nullptr);

}  // namespace peglab
