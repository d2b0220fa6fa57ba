# peglab::learners - policy-search learners behind one ask/tell interface (FD, REINFORCE,
# PI^2, PI^BB and CEM as one Gaussian search, CMA-ES), which see only numbers
# (RolloutSample, peglab/core/sample.hpp): no policy, task or engine.
add_library(peglab_learners SHARED
  src/common.cpp
  src/finite_differences.cpp
  src/reinforce.cpp
  src/pi2.cpp
  src/gaussian_search.cpp
  src/cmaes.cpp
  src/builtin.cpp)
add_library(peglab::learners ALIAS peglab_learners)
target_link_libraries(peglab_learners PUBLIC peglab::core Eigen3::Eigen
                                      PRIVATE fmt::fmt)
peglab_library(peglab_learners learners)
