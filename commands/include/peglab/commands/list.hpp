#pragma once
// `peglab list`: every entry of a catalog (backends, tasks, policies, learners, suite
// studies) with its origin, and the loaded plugins.

#include "peglab/plugin/catalog.hpp"

namespace peglab {

/// with_params: also every parameter (and a study's keys) with kind, default and range.
void print_list(const Catalog& catalog, bool with_params);

}  // namespace peglab
