# peglab::bench_raw_box2d - the peg-insertion scene written directly against Box2D 2.4.1
# (no peglab type), which peglab-bench times beside a peglab rollout of the same scene.
# Box2D's headers stay in this folder: the public header names no engine type.
add_library(peglab_bench_raw_box2d src/raw_box2d.cpp)
add_library(peglab::bench_raw_box2d ALIAS peglab_bench_raw_box2d)
target_include_directories(peglab_bench_raw_box2d PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(peglab_bench_raw_box2d PRIVATE box2d::box2d)
peglab_configure_target(peglab_bench_raw_box2d)
