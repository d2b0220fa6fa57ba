# peglab::policies - controllers that map (step, state) to an action: PD, the DMP of the
# seed report (eq. 4-15) and its linear Gaussian policy (eq. 1), with how the DMP and the
# linear policy are learned (their theta, exploration and costs: learnable.hpp). Kept apart
# from learners/, which see only numbers.
add_library(peglab_policies SHARED src/dmp.cpp src/builtin.cpp src/linear_gaussian.cpp
  src/costs.cpp src/samples.cpp src/learnable.cpp)
add_library(peglab::policies ALIAS peglab_policies)
target_link_libraries(peglab_policies PUBLIC peglab::core PRIVATE fmt::fmt)
peglab_library(peglab_policies policies)
