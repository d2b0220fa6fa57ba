# peglab::bench_raw_mujoco - the peg-insertion scene written directly against MuJoCo 2.2.2
# (no peglab type), which peglab-bench times beside a peglab rollout of the same scene.
# MuJoCo's headers stay in this folder: the public header names no engine type.
add_library(peglab_bench_raw_mujoco src/raw_mujoco.cpp)
add_library(peglab::bench_raw_mujoco ALIAS peglab_bench_raw_mujoco)
target_include_directories(peglab_bench_raw_mujoco PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(peglab_bench_raw_mujoco PRIVATE mujoco::mujoco)
peglab_configure_target(peglab_bench_raw_mujoco)
