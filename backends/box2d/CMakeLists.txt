# peglab::backend_box2d - the Box2D 2.4.1 adapter, registered as "box2d".
add_library(peglab_backend_box2d SHARED src/box2d_world.cpp)
add_library(peglab::backend_box2d ALIAS peglab_backend_box2d)
target_link_libraries(peglab_backend_box2d PUBLIC peglab::core PRIVATE box2d::box2d)
peglab_library(peglab_backend_box2d backend_box2d)

# The raw engine loop that peglab-bench compares peglab's rollouts with (bench/).
if(PEGLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
