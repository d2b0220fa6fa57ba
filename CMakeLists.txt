cmake_minimum_required(VERSION 3.22)
project(peglab VERSION 0.4.0 LANGUAGES CXX)

# Each engine is optional; asking for one that is not installed is a configure
# error that names the Debian package (see cmake/PeglabEngines.cmake).
option(PEGLAB_WITH_BOX2D "Build the Box2D 2.4 backend" ON)
option(PEGLAB_WITH_BULLET "Build the Bullet 3 backend (double precision)" ON)
option(PEGLAB_WITH_MUJOCO "Build the MuJoCo 2.2 backend" ON)
option(PEGLAB_WITH_ODE "Build the ODE 0.16 backend (double precision)" ON)
option(PEGLAB_WITH_DART "Build the DART 6.12 backend" ON)
option(PEGLAB_WERROR "Treat compiler warnings as errors (CI sets this)" OFF)
option(PEGLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (run-tests.sh --sanitize)" OFF)
option(PEGLAB_TSAN "Build with ThreadSanitizer (README \"Sanitizers\")" OFF)
# the Python module: off under the sanitizers (the interpreter is not instrumented)
if(PEGLAB_SANITIZE OR PEGLAB_TSAN)
  set(_python_default OFF)
else()
  set(_python_default ON)
endif()
option(PEGLAB_WITH_PYTHON "Build the Python module (pybind11) when pybind11 is found" ${_python_default})
# MPI: off under the sanitizers too (OpenMPI's own allocations would be reported as leaks)
option(PEGLAB_WITH_MPI "Run suites over MPI (distributed/) when OpenMPI is found" ${_python_default})
if(PEGLAB_SANITIZE AND PEGLAB_TSAN)
  message(FATAL_ERROR "PEGLAB_SANITIZE and PEGLAB_TSAN cannot be combined: use two build folders")
endif()

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(PEGLAB_TOP_LEVEL ON)
else()
  set(PEGLAB_TOP_LEVEL OFF)
endif()
option(PEGLAB_BUILD_TESTS "Build the doctest suite" ${PEGLAB_TOP_LEVEL})
option(PEGLAB_BUILD_BENCHMARKS "Build peglab-bench (Google Benchmark)" ${PEGLAB_TOP_LEVEL})

set(CMAKE_CXX_EXTENSIONS OFF)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(PeglabTarget)
include(PeglabEngines)
include(PeglabPlugin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)

add_subdirectory(core)
add_subdirectory(backends)
add_subdirectory(tasks/peg_insertion)
add_subdirectory(tasks/push_box)
add_subdirectory(policies)
add_subdirectory(learners)
add_subdirectory(plugin)
add_subdirectory(experiments)
set(PEGLAB_MPI_BUILT OFF)
if(PEGLAB_WITH_MPI)
  add_subdirectory(distributed)
endif()
add_subdirectory(cli)
set(PEGLAB_PYTHON_BUILT OFF)
if(PEGLAB_WITH_PYTHON)
  add_subdirectory(python)
endif()

# The installed package: find_package(peglab CONFIG) gives peglab::<folder> targets
# (cmake/peglabConfig.cmake.in) and peglab_add_plugin() (cmake/PeglabPlugin.cmake).
include(CMakePackageConfigHelpers)
set(PEGLAB_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/peglab)
install(EXPORT peglabTargets NAMESPACE peglab:: DESTINATION ${PEGLAB_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/peglabConfig.cmake.in
  ${PROJECT_BINARY_DIR}/peglabConfig.cmake INSTALL_DESTINATION ${PEGLAB_INSTALL_CMAKEDIR})
# SameMinorVersion: the plugin ABI may change with any minor version before 1.0
write_basic_package_version_file(${PROJECT_BINARY_DIR}/peglabConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/peglabConfig.cmake ${PROJECT_BINARY_DIR}/peglabConfigVersion.cmake
              cmake/PeglabPlugin.cmake
        DESTINATION ${PEGLAB_INSTALL_CMAKEDIR})

if(PEGLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(examples/plugin)
  add_subdirectory(tests)
endif()

if(PEGLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
