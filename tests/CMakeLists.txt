find_package(doctest REQUIRED)
find_package(Threads REQUIRED)
include(doctest)

# Unit tests of the engine-free parts.
add_executable(peglab_unit_tests
  unit/main.cpp unit/params_test.cpp unit/registry_test.cpp unit/random_test.cpp
  unit/dmp_test.cpp unit/peg_insertion_test.cpp unit/experiment_file_test.cpp
  unit/learning_problem_test.cpp unit/refine_test.cpp unit/start_state_test.cpp
  unit/task_scene_test.cpp unit/disturbance_test.cpp unit/distributed_suite_test.cpp
  unit/report_test.cpp unit/store_test.cpp unit/stats_test.cpp unit/statistics_test.cpp)
target_link_libraries(peglab_unit_tests PRIVATE
  peglab::core peglab::policies peglab::task_peg_insertion peglab::experiments peglab::study
  peglab::study_learning peglab::study_tuning peglab::study_dimensions peglab::study_disturbance peglab::stats
  peglab::builtin peglab::commands doctest::doctest fmt::fmt)
# the distributed-suite test runs the CLI tests' mini suite
target_compile_definitions(peglab_unit_tests PRIVATE
  PEGLAB_TEST_CLI_DIR="${CMAKE_CURRENT_SOURCE_DIR}/cli")
peglab_configure_target(peglab_unit_tests)
doctest_discover_tests(peglab_unit_tests)

# The backend conformance suite: written once, run once per built backend; every
# case appears in ctest as <case>_<backend>.
add_executable(peglab_conformance_tests backends/main.cpp backends/conformance_test.cpp
  backends/refinement_test.cpp backends/disturbance_test.cpp backends/multi_body_test.cpp)
target_link_libraries(peglab_conformance_tests PRIVATE
  peglab::core peglab::backends peglab::policies peglab::task_peg_insertion peglab::experiments
  peglab::builtin doctest::doctest)
peglab_configure_target(peglab_conformance_tests)
foreach(engine BOX2D BULLET MUJOCO ODE DART)
  string(TOLOWER ${engine} name)
  if(PEGLAB_WITH_${engine})
    doctest_discover_tests(peglab_conformance_tests
      EXTRA_ARGS --backend=${name}
      TEST_SUFFIX _${name})
  endif()
endforeach()

# The engine settings the refinement study chose, one case per setting (engine-specific).
add_executable(peglab_backend_settings_tests backends/settings_test.cpp)
target_link_libraries(peglab_backend_settings_tests PRIVATE
  peglab::core peglab::backends peglab::policies peglab::task_peg_insertion doctest::doctest
  Threads::Threads)
foreach(engine BOX2D BULLET MUJOCO ODE DART)
  if(PEGLAB_WITH_${engine})
    target_compile_definitions(peglab_backend_settings_tests PRIVATE PEGLAB_HAVE_${engine}=1)
  endif()
endforeach()
peglab_configure_target(peglab_backend_settings_tests)
doctest_discover_tests(peglab_backend_settings_tests)

# The command line's contract: exit statuses, messages, byte-identical CSV.
add_test(NAME cli_contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:peglab>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
# The malformed-input corpus and a fuzz pass over the shipped experiment files (issue 10):
# every bad input exits 2 with its message before any work; no mutation crashes or hangs.
add_test(NAME cli_bad_inputs
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_inputs.py $<TARGET_FILE:peglab>
          ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_inputs.toml ${PROJECT_SOURCE_DIR}/experiments 2000)
add_subdirectory(learners)
add_subdirectory(real_task)
add_subdirectory(plugins)

# Plugins loaded by the stock peglab (issue 11): --plugin, PEGLAB_PLUGIN_PATH and files'
# plugins keys; origins in `peglab list`; refusals (ABI, duplicates, no entry point).
add_test(NAME cli_plugins
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/plugin_test.sh $<TARGET_FILE:peglab>
          $<TARGET_FILE:peglab_example_plugin> $<TARGET_FILE_DIR:peglab_test_duplicate_plugin>
          ${CMAKE_CURRENT_BINARY_DIR}/plugin_out ${PROJECT_SOURCE_DIR})
# Shard and merge (issue 13): whole suite == 3 shards merged, byte for byte; refusals.
add_test(NAME cli_shard_merge
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/shard_test.sh $<TARGET_FILE:peglab>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/shard_out)
# MPI (issue 13): one process == mpirun -n 3 == 3 shards merged, byte for byte; a worker
# killed and resumed; errors once from rank 0. Skipped (77) where MPI was configured out.
set(_mpiexec "")
if(PEGLAB_MPI_BUILT)
  set(_mpiexec ${PEGLAB_MPIEXEC})
endif()
add_test(NAME cli_mpi
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_test.sh $<TARGET_FILE:peglab>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_out "${_mpiexec}"
          $<TARGET_FILE:peglab_test_extra_plugin>)
set_tests_properties(cli_mpi PROPERTIES SKIP_RETURN_CODE 77)
# The scheduling simulation behind docs/benchmarks.md "Suites over MPI": known answers.
add_test(NAME schedule_sim
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/schedule_sim_test.py ${PROJECT_SOURCE_DIR})
# The installed package: cmake --install into a scratch prefix, the example plugin built
# against it with find_package(peglab), loaded by the installed peglab.
add_test(NAME installed_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/install_test.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_out ${CMAKE_CXX_COMPILER})

# The docs' commands as written (issue 25): README's tour run, every other peglab line in
# docs/ and the READMEs checked (tests/cli/docs_test.py says how far). Needs the example
# plugin, which the tour loads.
add_test(NAME docs_commands
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/docs_test.py ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/docs_out)

# The rollout player (issue 14): a self-contained page, checked in headless Chromium.
add_test(NAME cli_render
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/render_test.sh $<TARGET_FILE:peglab>
          $<TARGET_FILE:peglab_example_plugin> ${CMAKE_CURRENT_BINARY_DIR}/render_out)

add_test(NAME cli_suite
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/suite_test.sh $<TARGET_FILE:peglab>
          ${CMAKE_CURRENT_BINARY_DIR}/suite_out)
add_subdirectory(bench)

# The Python module (issue 14) with Debian's python3-pytest: the API against the CLI's
# CSVs and learn records, bad arguments, a plugin task, and the Gymnasium contract.
if(PEGLAB_PYTHON_BUILT)
  add_test(NAME python_api
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python_api PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PEGLAB_CLI=$<TARGET_FILE:peglab>;PEGLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};PEGLAB_EXAMPLE_PLUGIN=$<TARGET_FILE:peglab_example_plugin>;PEGLAB_PLUGIN_PATH=")
else()
  message(STATUS "peglab: python_api test skipped: the Python module is not built")
endif()
