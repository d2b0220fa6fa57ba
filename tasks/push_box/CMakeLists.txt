# peglab::task_push_box - the smallest built-in task: docs/plugins.md "Adding a task" walks through
# it, and tests/cli runs it on every backend, so the example cannot rot.
add_library(peglab_task_push_box SHARED src/push_box.cpp)
add_library(peglab::task_push_box ALIAS peglab_task_push_box)
target_link_libraries(peglab_task_push_box PUBLIC peglab::core)
peglab_library(peglab_task_push_box task_push_box)
