# An example peglab plugin, built against an installed peglab:
#   cmake -S examples/plugin -B build-plugin -DCMAKE_PREFIX_PATH=<peglab prefix>
#   cmake --build build-plugin
#   <prefix>/bin/peglab --plugin build-plugin/libpeglab_example_plugin.so list
# The peglab tree also builds it (tests/cli/plugin_test.sh loads it), without find_package.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.22)
  project(peglab_example_plugin LANGUAGES CXX)
  find_package(peglab 0.5 CONFIG REQUIRED)
  find_package(fmt REQUIRED)  # friction_sweep.cpp formats its report with it
endif()

peglab_add_plugin(peglab_example_plugin src/example_plugin.cpp src/pusher_box.cpp
                  src/via_points.cpp src/friction_sweep.cpp)
# friction_sweep is a suite study: it builds on the learning study's groups and reports
# Wilson intervals
target_link_libraries(peglab_example_plugin PRIVATE peglab::study_learning peglab::stats
                                                    fmt::fmt)
# its figure module beside the library, where peglab looks for a plugin's (StudyEntry)
add_custom_command(TARGET peglab_example_plugin POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different
          ${CMAKE_CURRENT_SOURCE_DIR}/friction_sweep_figures.py
          $<TARGET_FILE_DIR:peglab_example_plugin>/friction_sweep_figures.py)
