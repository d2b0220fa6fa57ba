#pragma once

#include "peglab/plugin/catalog.hpp"

namespace peglab {

/// Every built-in backend, task, policy and learner, with origin "built-in". Plugins add
/// to it at run time (peglab/plugin/loader.hpp); a task built into the tree adds one line
/// in catalog.cpp.
Catalog builtin_catalog();

}  // namespace peglab
