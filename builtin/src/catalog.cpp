#include "peglab/builtin/catalog.hpp"

#include "peglab/backends/builtin.hpp"
#include "peglab/learners/builtin.hpp"
#include "peglab/policies/builtin.hpp"
#include "peglab/studies/dimensions.hpp"
#include "peglab/studies/disturbance.hpp"
#include "peglab/studies/filmstrip.hpp"
#include "peglab/studies/landscape.hpp"
#include "peglab/studies/learning.hpp"
#include "peglab/studies/refinement.hpp"
#include "peglab/studies/seed_claims.hpp"
#include "peglab/studies/sensitivity.hpp"
#include "peglab/studies/transfer.hpp"
#include "peglab/studies/tuning.hpp"
#include "peglab/tasks/peg_insertion.hpp"
#include "peglab/tasks/push_box.hpp"

namespace peglab {

void register_builtin_studies(Registry<StudyEntry>& registry) {
  registry.add(LearningStudy::entry());
  registry.add(TuningStudy::entry());
  registry.add(LandscapeStudy::entry());
  registry.add(StepRefinementStudy::entry());
  registry.add(TransferStudy::entry());
  registry.add(FilmstripStudy::entry());
  registry.add(DisturbanceStudy::entry(false));  // [robustness]
  registry.add(DisturbanceStudy::entry(true));   // [stability]
  registry.add(SensitivityStudy::entry());
  registry.add(DimensionsStudy::entry());
  registry.add(SeedClaimsStudy::entry());
}

Catalog builtin_catalog() {
  Catalog catalog;
  register_builtin_backends(catalog.backends);
  catalog.tasks.add(peg_insertion_task());
  catalog.tasks.add(push_box_task());
  register_builtin_policies(catalog.policies);
  register_builtin_learners(catalog.learners);
  register_builtin_studies(catalog.studies);
  return catalog;
}

}  // namespace peglab
