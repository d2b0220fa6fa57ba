#include "peglab/builtin/catalog.hpp"
#include "peglab/commands/cli.hpp"
#ifdef PEGLAB_WITH_MPI
#include "peglab/distributed/mpi_messenger.hpp"
#endif

// The stock `peglab`: the built-in catalog; plugins are loaded by run_cli. Started by an
// MPI launcher (mpirun, srun), `peglab suite` runs as one coordinator and workers.
int main(int argc, char** argv) {
  peglab::Catalog catalog = peglab::builtin_catalog();
#ifdef PEGLAB_WITH_MPI
  const auto messenger = peglab::open_mpi_if_launched(&argc, &argv);
  return peglab::run_cli(argc, argv, catalog, messenger.get());
#else
  return peglab::run_cli(argc, argv, catalog);
#endif
}
