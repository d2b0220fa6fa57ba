# peglab_study(<name> SOURCES <files>... [FIGURES <module.py>] [DEPENDS <targets>...]):
# a built-in suite study in studies/<name>/ as library peglab::study_<name>: its figure
# module is found in the source folder (PEGLAB_STUDY_SOURCE_DIR) or, installed, in
# share/peglab/figures beside the driver.
function(peglab_study name)
  cmake_parse_arguments(STUDY "" "FIGURES" "SOURCES;DEPENDS" ${ARGN})
  set(target peglab_study_${name})
  add_library(${target} SHARED ${STUDY_SOURCES})
  add_library(peglab::study_${name} ALIAS ${target})
  target_link_libraries(${target} PUBLIC peglab::study ${STUDY_DEPENDS}
                                  PRIVATE peglab::stats fmt::fmt)
  target_compile_definitions(${target} PRIVATE
    PEGLAB_STUDY_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  peglab_library(${target} study_${name})
  if(STUDY_FIGURES)
    install(FILES ${STUDY_FIGURES} DESTINATION ${PEGLAB_INSTALLED_FIGURES_DIR})
  endif()
endfunction()
