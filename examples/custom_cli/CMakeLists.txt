# A program of one's own with the stock command line (peglab::commands): the built-in
# catalog plus a task compiled in, no plugin needed.
#   cmake -S examples/custom_cli -B build-cli -DCMAKE_PREFIX_PATH=<peglab prefix>
#   cmake --build build-cli && build-cli/my_peglab rollout --task slide --policy pd
cmake_minimum_required(VERSION 3.22)
project(peglab_custom_cli LANGUAGES CXX)
find_package(peglab 0.5 CONFIG REQUIRED)

add_executable(my_peglab main.cpp)
target_link_libraries(my_peglab PRIVATE peglab::commands peglab::builtin)
