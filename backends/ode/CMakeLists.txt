# peglab::backend_ode - the ODE 0.16.2 adapter (double precision), registered as "ode".
#
# ODE ships no CMake config: cmake/PeglabEngines.cmake finds it through pkg-config (ode.pc,
# whose precision=dDOUBLE says which build it is) as the imported target PkgConfig::PEGLAB_ODE.
# No ODE type appears in the public header, so it stays PRIVATE.
add_library(peglab_backend_ode SHARED src/ode_world.cpp)
add_library(peglab::backend_ode ALIAS peglab_backend_ode)
target_link_libraries(peglab_backend_ode PUBLIC peglab::core PRIVATE PkgConfig::PEGLAB_ODE)
peglab_library(peglab_backend_ode backend_ode)

# The raw engine loop that peglab-bench compares peglab's rollouts with (bench/).
if(PEGLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
