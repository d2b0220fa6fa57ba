# peglab::bench_raw_bullet - the peg-insertion scene written directly against Bullet 3.24
# (double precision; no peglab type), which peglab-bench times beside a peglab rollout of
# the same scene. Uses the include directory and -float64 libraries found by the parent
# folder's CMakeLists.txt; Bullet's headers stay in this folder.
add_library(peglab_bench_raw_bullet src/raw_bullet.cpp)
add_library(peglab::bench_raw_bullet ALIAS peglab_bench_raw_bullet)
target_include_directories(peglab_bench_raw_bullet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(peglab_bench_raw_bullet SYSTEM PRIVATE "${_peglab_bullet_include}")
target_compile_definitions(peglab_bench_raw_bullet PRIVATE BT_USE_DOUBLE_PRECISION)
target_link_libraries(peglab_bench_raw_bullet PRIVATE ${_peglab_bullet_libs})
peglab_configure_target(peglab_bench_raw_bullet)
