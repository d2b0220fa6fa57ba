# peglab::policies - controllers that map (step, state) to an action: PD and the DMP of
# the seed report (eq. 4-15). Kept apart from learners/, which see only numbers.
add_library(peglab_policies SHARED src/dmp.cpp src/builtin.cpp src/linear_gaussian.cpp)
add_library(peglab::policies ALIAS peglab_policies)
target_link_libraries(peglab_policies PUBLIC peglab::core)
peglab_library(peglab_policies policies)
