// Registers a new policy and a task under a built-in name: the loader must refuse the
// whole plugin, naming both origins, and add neither entry.
#include "peglab/plugin/plugin.hpp"

PEGLAB_PLUGIN(catalog) {
  peglab::PolicyEntry fresh;
  fresh.name = "never_added";
  fresh.description = "must not appear: its plugin is refused";
  catalog.policies.add(std::move(fresh));
  peglab::TaskEntry task;
  task.name = "peg_insertion";
  task.description = "a second peg_insertion";
  catalog.tasks.add(std::move(task));
}
