#pragma once
// peglab::mpi: a Messenger (peglab/study/messenger.hpp) over MPI_COMM_WORLD.

#include <memory>

#include "peglab/study/messenger.hpp"

namespace peglab {

/// True if an MPI launcher started this process (mpirun/mpiexec of OpenMPI or MPICH, or
/// srun with PMI/PMIx), from the variables they set. PEGLAB_MPI=0 says no, PEGLAB_MPI=1
/// yes, whatever the environment.
bool launched_by_mpi();

/// If launched_by_mpi(): MPI initialised (threads: funneled, only this thread talks) and
/// a Messenger over MPI_COMM_WORLD, which finalises MPI when destroyed; else nullptr and
/// MPI untouched, so a plain `peglab` never starts MPI.
std::unique_ptr<Messenger> open_mpi_if_launched(int* argc, char*** argv);

}  // namespace peglab
