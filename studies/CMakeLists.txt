# The built-in suite studies, one library per folder (peglab::study_<name>), in the order
# they depend on each other; builtin/ registers them.
include(PeglabStudy)
foreach(study learning tuning landscape refinement transfer filmstrip disturbance sensitivity dimensions
        seed_claims)
  add_subdirectory(${study})
endforeach()
