# The learners on the real task (issue 4): FD, REINFORCE and PI^2 driven through the C++
# API on the peg insertion with Box2D and fixed seeds, with the settings of
# experiments/seed_dmp.toml and experiments/seed_linear.toml. Needs the Box2D backend.
if(PEGLAB_WITH_BOX2D)
  add_executable(peglab_real_task_tests real_task_test.cpp)
  target_link_libraries(peglab_real_task_tests PRIVATE
    peglab::learners peglab::policies peglab::backends peglab::task_peg_insertion peglab::core
    doctest::doctest)
  peglab_configure_target(peglab_real_task_tests)
  doctest_discover_tests(peglab_real_task_tests)
endif()
