# Tests of issue 6 (performance): the rollout's per-step loop never allocates (on every
# built backend), and the raw engine loops that peglab-bench times simulate exactly what
# a peglab rollout does.

# Its own executable: it replaces the global operator new/delete and the malloc family
# to count heap allocations, which no other test binary should inherit. Not built under
# the sanitizers: AddressSanitizer owns malloc itself, and counting through it would
# count its own bookkeeping.
if(NOT PEGLAB_SANITIZE)
  add_executable(peglab_alloc_tests alloc_test.cpp)
  target_link_libraries(peglab_alloc_tests PRIVATE
    peglab::core peglab::backends peglab::policies peglab::task_peg_insertion doctest::doctest)
  foreach(engine BOX2D BULLET MUJOCO ODE DART)
    if(PEGLAB_WITH_${engine})
      target_compile_definitions(peglab_alloc_tests PRIVATE PEGLAB_HAVE_${engine}=1)
    endif()
  endforeach()
  peglab_configure_target(peglab_alloc_tests)
  doctest_discover_tests(peglab_alloc_tests)
endif()

# The raw loops live in backends/<engine>/bench/, built with the benchmarks.
if(PEGLAB_BUILD_BENCHMARKS)
  add_executable(peglab_bench_equivalence_tests bench_equivalence_test.cpp)
  target_link_libraries(peglab_bench_equivalence_tests PRIVATE
    peglab::core peglab::backends peglab::policies peglab::task_peg_insertion doctest::doctest)
  foreach(engine BOX2D BULLET MUJOCO ODE DART)
    string(TOLOWER ${engine} name)
    if(PEGLAB_WITH_${engine})
      target_link_libraries(peglab_bench_equivalence_tests PRIVATE peglab::bench_raw_${name})
      target_compile_definitions(peglab_bench_equivalence_tests PRIVATE PEGLAB_HAVE_${engine}=1)
    endif()
  endforeach()
  peglab_configure_target(peglab_bench_equivalence_tests)
  doctest_discover_tests(peglab_bench_equivalence_tests)
endif()
