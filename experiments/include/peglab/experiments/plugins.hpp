#pragma once
// Plugins that experiment and suite files declare: `plugins = ["libmy_task.so", ...]` in
// [experiment] or [suite], paths relative to the file. Loaded before the file is checked,
// so that the names it uses are known.

#include <string>
#include <vector>

#include "peglab/plugin/catalog.hpp"

namespace peglab {

/// The [experiment] plugins of the experiment file at path (after the "table.key=value"
/// sets, as `peglab learn --set` applies them).
void load_experiment_plugins(Catalog& catalog, const std::string& path,
                             const std::vector<std::string>& sets = {});

/// The [suite] plugins of the suite file at path, then those of every experiment file it
/// names ([learning.*], [landscape], [refinement]).
void load_suite_plugins(Catalog& catalog, const std::string& path);

}  // namespace peglab
