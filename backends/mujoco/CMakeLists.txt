# peglab::backend_mujoco - the MuJoCo 2.2.2 adapter, registered as "mujoco".
add_library(peglab_backend_mujoco SHARED src/mujoco_world.cpp)
add_library(peglab::backend_mujoco ALIAS peglab_backend_mujoco)
target_link_libraries(peglab_backend_mujoco PUBLIC peglab::core PRIVATE mujoco::mujoco)
peglab_library(peglab_backend_mujoco backend_mujoco)

# The raw engine loop that peglab-bench compares peglab's rollouts with (bench/).
if(PEGLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
