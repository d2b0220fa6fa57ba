# An example peglab plugin, built against an installed peglab:
#   cmake -S examples/plugin -B build-plugin -DCMAKE_PREFIX_PATH=<peglab prefix>
#   cmake --build build-plugin
#   <prefix>/bin/peglab --plugin build-plugin/libpeglab_example_plugin.so list
# The peglab tree also builds it (tests/cli/plugin_test.sh loads it), without find_package.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.22)
  project(peglab_example_plugin LANGUAGES CXX)
  find_package(peglab 0.5 CONFIG REQUIRED)
endif()

peglab_add_plugin(peglab_example_plugin src/example_plugin.cpp src/pusher_box.cpp)
