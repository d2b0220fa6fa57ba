# peglab::builtin - builtin_catalog(): every built-in backend, task, policy, learner and
# suite study in one Catalog (what the stock `peglab`, the Python module and a program of
# one's own start from).
add_library(peglab_builtin SHARED src/catalog.cpp)
add_library(peglab::builtin ALIAS peglab_builtin)
target_link_libraries(peglab_builtin
  PUBLIC peglab::plugin
  PRIVATE peglab::backends peglab::task_peg_insertion peglab::task_push_box peglab::policies
          peglab::learners peglab::study_learning peglab::study_tuning peglab::study_landscape
          peglab::study_refinement peglab::study_transfer peglab::study_filmstrip
          peglab::study_disturbance peglab::study_sensitivity peglab::study_dimensions
          peglab::study_seed_claims)
peglab_library(peglab_builtin builtin)
