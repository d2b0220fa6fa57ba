# Known-answer tests of the learners (FD, REINFORCE, PI^2), the trajectory -> sample
# adapters, the cost functions, the linear Gaussian policy and the example plugin's
# via_points policy. Engine-free: no backend.
add_executable(peglab_learner_tests
  main.cpp
  finite_differences_test.cpp
  reinforce_test.cpp
  pi2_test.cpp
  divergence_test.cpp
  samples_test.cpp
  linear_gaussian_test.cpp
  builtin_test.cpp
  step_bound_test.cpp
  gaussian_search_test.cpp
  cmaes_test.cpp
  via_points_test.cpp
  # the example plugin's learnable policy, compiled in: its known answers are tested here
  ${PROJECT_SOURCE_DIR}/examples/plugin/src/via_points.cpp)
target_link_libraries(peglab_learner_tests PRIVATE
  peglab::learners peglab::policies peglab::core doctest::doctest)
peglab_configure_target(peglab_learner_tests)
doctest_discover_tests(peglab_learner_tests)

# CMA-ES against Debian's python3-cmaes (issue 12): evaluations to f < 1e-8 on sphere,
# ellipsoid and Rosenbrock in 2, 5 and 10 dimensions over 20 seeds (compare_cmaes.py).
add_executable(peglab_cmaes_evaluations cmaes_evaluations.cpp)
target_link_libraries(peglab_cmaes_evaluations PRIVATE peglab::learners fmt::fmt)
peglab_configure_target(peglab_cmaes_evaluations)
add_test(NAME cmaes_matches_python_cmaes
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_cmaes.py
          $<TARGET_FILE:peglab_cmaes_evaluations> 20)
