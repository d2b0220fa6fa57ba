#pragma once
// The `peglab` command line, callable as a library: a program with its own Catalog
// (builtin_catalog() plus its own entries) gets the stock CLI with run_cli(argc, argv,
// catalog), or calls one command directly (peglab/commands/<command>.hpp: run_rollout,
// run_compare, run_render, run_refine, run_check_task, run_robustness, run_learn,
// print_list; run_suite and run_merge are peglab/study/suite.hpp's).

#include "peglab/plugin/catalog.hpp"

namespace peglab {

class Messenger;

/// The `peglab` command line over catalog. Before the command runs, the plugins named by
/// --plugin, PEGLAB_PLUGIN_PATH and the experiment or suite file's plugins keys are
/// loaded into catalog. Returns the process exit status: 0 success, 1 a failure while
/// running, 2 bad usage or bad input (InputError).
/// messenger: set when an MPI launcher started this process (peglab::mpi's
/// open_mpi_if_launched); then `suite` runs as coordinator (rank 0) and workers, and any
/// other command is refused (exit 2).
int run_cli(int argc, char** argv, Catalog& catalog, Messenger* messenger = nullptr);

}  // namespace peglab
