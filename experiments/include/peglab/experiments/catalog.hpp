#pragma once

#include "peglab/core/catalog.hpp"

namespace peglab {

/// Every built-in backend, task and policy. A new task plugin adds one line here.
Catalog builtin_catalog();

}  // namespace peglab
