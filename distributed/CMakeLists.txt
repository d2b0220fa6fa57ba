# peglab::mpi - the Messenger of peglab::study over MPI (OpenMPI from Debian), so
# that `mpirun -n N peglab suite FILE` (or `srun`) runs one coordinator and N-1 workers.
# Optional like the engines: without MPI (apt-get install libopenmpi-dev openmpi-bin) the
# executable runs suites in one process, and the MPI test says it was skipped.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only: no libmpi_cxx
find_package(MPI COMPONENTS CXX QUIET)
if(NOT MPI_CXX_FOUND)
  message(STATUS "peglab: MPI not found, suites run in one process (Debian: apt-get install libopenmpi-dev openmpi-bin)")
  set(PEGLAB_MPI_BUILT OFF PARENT_SCOPE)
  return()
endif()
set(PEGLAB_MPI_BUILT ON PARENT_SCOPE)
# the launcher the tests use: the one that belongs to this MPI
find_program(PEGLAB_MPIEXEC NAMES ${MPIEXEC_EXECUTABLE} mpirun mpiexec)
set(PEGLAB_MPIEXEC ${PEGLAB_MPIEXEC} PARENT_SCOPE)

add_library(peglab_mpi SHARED src/mpi_messenger.cpp)
add_library(peglab::mpi ALIAS peglab_mpi)
target_link_libraries(peglab_mpi PUBLIC peglab::study PRIVATE MPI::MPI_CXX fmt::fmt)
peglab_library(peglab_mpi mpi)
