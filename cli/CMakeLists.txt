# The `peglab` executable: the built-in catalog and the command line of peglab::experiments.
# Installed beside the libraries (RPATH $ORIGIN/../lib), with the figure script in
# share/peglab, where an installed peglab looks for it.
add_executable(peglab main.cpp)
target_link_libraries(peglab PRIVATE peglab::commands peglab::builtin)
if(PEGLAB_MPI_BUILT)
  # started by mpirun/srun: one coordinator and workers (distributed/)
  target_link_libraries(peglab PRIVATE peglab::mpi)
  target_compile_definitions(peglab PRIVATE PEGLAB_WITH_MPI=1)
endif()
peglab_configure_target(peglab)
set_target_properties(peglab PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS peglab EXPORT peglabTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
