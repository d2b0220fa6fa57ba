# peglab::bench_raw_dart - the peg-insertion scene written directly against DART 6.12 (no
# peglab type), which peglab-bench times beside a peglab rollout of the same scene. DART's
# headers stay in this folder.
add_library(peglab_bench_raw_dart src/raw_dart.cpp)
add_library(peglab::bench_raw_dart ALIAS peglab_bench_raw_dart)
target_include_directories(peglab_bench_raw_dart PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(peglab_bench_raw_dart PRIVATE dart)
peglab_configure_target(peglab_bench_raw_dart)
