# peglab's Python module (issue 14): _peglab (pybind11) plus the pure-Python package
# python/peglab/ (catalog helpers, peglab.gym). Built when pybind11 and Python's headers
# are found (-DPEGLAB_WITH_PYTHON=OFF to leave it out); the build tree's package is
# build/python/peglab, importable with PYTHONPATH=build/python, and `cmake --install`
# puts it in <prefix>/lib/python3/dist-packages/peglab.
# Debian's interpreter, which the README's commands and the tests use, not whatever
# python3 comes first on PATH (a pyenv shim would give other headers)
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
find_package(TBB CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND OR NOT TBB_FOUND)
  message(STATUS "peglab: Python module not built (Debian: apt-get install pybind11-dev python3-dev python3-numpy)")
  set(PEGLAB_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()
set(PEGLAB_PYTHON_BUILT ON PARENT_SCOPE)

pybind11_add_module(_peglab NO_EXTRAS src/module.cpp)
target_link_libraries(_peglab PRIVATE peglab::builtin peglab::experiments peglab::plugin peglab::core TBB::tbb)
target_compile_options(_peglab PRIVATE -Wall -Wextra)
set(_package_dir ${PROJECT_BINARY_DIR}/python/peglab)
set_target_properties(_peglab PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_package_dir}
                                         INSTALL_RPATH "$ORIGIN/../../..")

# the pure-Python files, copied beside the module at build time
set(_sources __init__.py gym.py)
set(_copied)
foreach(file ${_sources})
  add_custom_command(OUTPUT ${_package_dir}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/peglab/${file} ${_package_dir}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/peglab/${file})
  list(APPEND _copied ${_package_dir}/${file})
endforeach()
add_custom_target(peglab_python_files ALL DEPENDS ${_copied})
add_dependencies(_peglab peglab_python_files)

set(PEGLAB_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
    "where cmake --install puts the peglab Python package (relative to the prefix)")
install(TARGETS _peglab LIBRARY DESTINATION ${PEGLAB_PYTHON_INSTALL_DIR}/peglab)
foreach(file ${_sources})
  install(FILES peglab/${file} DESTINATION ${PEGLAB_PYTHON_INSTALL_DIR}/peglab)
endforeach()
