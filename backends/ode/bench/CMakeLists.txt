# peglab::bench_raw_ode - the peg-insertion scene written directly against ODE 0.16 (double
# precision; no peglab type), which peglab-bench times beside a peglab rollout of the same
# scene. ODE's headers stay in this folder.
add_library(peglab_bench_raw_ode src/raw_ode.cpp)
add_library(peglab::bench_raw_ode ALIAS peglab_bench_raw_ode)
target_include_directories(peglab_bench_raw_ode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(peglab_bench_raw_ode PRIVATE PkgConfig::PEGLAB_ODE)
peglab_configure_target(peglab_bench_raw_ode)
