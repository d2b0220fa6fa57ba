# The learners on the real task (issue 4): each test loads experiments/seed_dmp.toml or
# experiments/seed_linear.toml and runs the loop of `peglab learn` on Box2D with a fixed
# seed. Needs the Box2D backend.
if(PEGLAB_WITH_BOX2D)
  add_executable(peglab_real_task_tests real_task_test.cpp)
  target_link_libraries(peglab_real_task_tests PRIVATE peglab::experiments peglab::builtin doctest::doctest)
  target_compile_definitions(peglab_real_task_tests PRIVATE
    PEGLAB_EXPERIMENTS_DIR="${PROJECT_SOURCE_DIR}/experiments")
  peglab_configure_target(peglab_real_task_tests)
  doctest_discover_tests(peglab_real_task_tests)
endif()
