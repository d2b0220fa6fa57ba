# peglab::task_push_box - the smallest task plugin: README "Adding a task" walks through
# it, and tests/cli runs it on every backend, so the example cannot rot.
add_library(peglab_task_push_box src/push_box.cpp)
add_library(peglab::task_push_box ALIAS peglab_task_push_box)
target_include_directories(peglab_task_push_box PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(peglab_task_push_box PUBLIC peglab::core)
peglab_configure_target(peglab_task_push_box)
