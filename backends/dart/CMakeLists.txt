# peglab::backend_dart - the DART 6.12 adapter, registered as "dart".
#
# DART's config (found in cmake/PeglabEngines.cmake) exports the targets dart and
# dart-collision-ode. No DART type appears in the public header, so they stay PRIVATE.
add_library(peglab_backend_dart SHARED src/dart_world.cpp)
add_library(peglab::backend_dart ALIAS peglab_backend_dart)
target_link_libraries(peglab_backend_dart PUBLIC peglab::core PRIVATE dart dart-collision-ode)
peglab_library(peglab_backend_dart backend_dart)

# The raw engine loop that peglab-bench compares peglab's rollouts with (bench/).
if(PEGLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
