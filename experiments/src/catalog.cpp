#include "peglab/experiments/catalog.hpp"

#include "peglab/backends/builtin.hpp"
#include "peglab/learners/builtin.hpp"
#include "peglab/policies/builtin.hpp"
#include "peglab/tasks/peg_insertion.hpp"
#include "peglab/tasks/push_box.hpp"

namespace peglab {

Catalog builtin_catalog() {
  Catalog catalog;
  register_builtin_backends(catalog.backends);
  catalog.tasks.add(peg_insertion_task());
  catalog.tasks.add(push_box_task());
  register_builtin_policies(catalog.policies);
  register_builtin_learners(catalog.learners);
  return catalog;
}

}  // namespace peglab
