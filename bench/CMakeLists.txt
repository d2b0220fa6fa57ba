# peglab-bench: peglab's rollouts beside the raw engine loops (backends/<engine>/bench/),
# batch rollouts on 1 and 2 threads, reset cost, learner updates. See docs/benchmarks.md.
find_package(benchmark REQUIRED)
find_package(TBB REQUIRED CONFIG)

add_executable(peglab-bench peglab_bench.cpp)
target_link_libraries(peglab-bench PRIVATE
  peglab::core peglab::backends peglab::policies peglab::task_peg_insertion peglab::learners
  benchmark::benchmark TBB::tbb)
foreach(engine BOX2D BULLET MUJOCO ODE DART)
  string(TOLOWER ${engine} name)
  if(PEGLAB_WITH_${engine})
    target_link_libraries(peglab-bench PRIVATE peglab::bench_raw_${name})
    target_compile_definitions(peglab-bench PRIVATE PEGLAB_HAVE_${engine}=1)
  endif()
endforeach()
peglab_configure_target(peglab-bench)
