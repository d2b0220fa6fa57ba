#pragma once
// pusher_box: the example of a task with more than one pushed body (docs/plugins.md,
// "Tasks with several bodies").

#include "peglab/core/task.hpp"

namespace peglab_example {

/// The registry entry of task "pusher_box".
peglab::TaskEntry pusher_box_task();

}  // namespace peglab_example
