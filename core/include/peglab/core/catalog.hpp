#pragma once
// The registries of one program: what backends, tasks and policies it knows.

#include "peglab/core/backend.hpp"
#include "peglab/core/policy.hpp"
#include "peglab/core/registry.hpp"
#include "peglab/core/task.hpp"

namespace peglab {

struct Catalog {
  Registry<BackendEntry> backends{"backend"};
  Registry<TaskEntry> tasks{"task"};
  Registry<PolicyEntry> policies{"policy"};
};

}  // namespace peglab
