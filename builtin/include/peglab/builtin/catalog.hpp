#pragma once

#include "peglab/core/registry.hpp"
#include "peglab/plugin/catalog.hpp"

namespace peglab {

/// Every built-in backend, task, policy, learner and suite study, with origin "built-in".
/// Plugins add to it at run time (peglab/plugin/loader.hpp); a task, policy, learner or
/// study built into the tree adds one line here (builtin/src/catalog.cpp).
Catalog builtin_catalog();

/// Registers the built-in studies (studies/<name>/) in the order a suite runs them.
void register_builtin_studies(Registry<StudyEntry>& registry);

}  // namespace peglab
