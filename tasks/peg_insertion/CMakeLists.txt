# peglab::task_peg_insertion - the seed report's peg-in-slot task, built only through
# core's World interface.
add_library(peglab_task_peg_insertion SHARED src/peg_insertion.cpp)
add_library(peglab::task_peg_insertion ALIAS peglab_task_peg_insertion)
target_link_libraries(peglab_task_peg_insertion PUBLIC peglab::core PRIVATE fmt::fmt)
peglab_library(peglab_task_peg_insertion task_peg_insertion)
