# peglab_configure_target(<target>): the per-target flags every peglab target uses.
# Kept per target (never project-wide) so that peglab can be embedded.
function(peglab_configure_target target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
    if(PEGLAB_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
    if(PEGLAB_TSAN)
      # ThreadSanitizer (docs/testing.md: the runs and suppressions it needs)
      # PUBLIC: whatever links a peglab target (a plugin, installed or not) is built the same way
      target_compile_options(${target} PUBLIC -fsanitize=thread -fno-omit-frame-pointer)
      target_link_options(${target} PUBLIC -fsanitize=thread)
    endif()
    if(PEGLAB_SANITIZE)
      # AddressSanitizer + UndefinedBehaviorSanitizer; any UB report fails the test
      # PUBLIC: a plugin must be compiled with ASan too (Eigen allocates differently under
      # it; the plugin loader refuses a mismatch), so the flags come with every target
      target_compile_options(${target} PUBLIC -fsanitize=address,undefined
                             -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
      target_link_options(${target} PUBLIC -fsanitize=address,undefined)
      # Eigen turns off "malloc is already aligned" under ASan and then frees through an
      # offset pointer; libdart (built without ASan) frees the same Eigen storage with plain
      # free(), and the dynamic linker may pair one's resize() with the other's destructor:
      # a bad-free in BoxedLcpConstraintSolver (CI, 2026-12-21). glibc's and ASan's malloc
      # both return 16-byte-aligned blocks on x86-64, so Debian's choice (1) is kept here.
      target_compile_definitions(${target} PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
      # GCC 12 reports false maybe-uninitialized warnings in instrumented code (std::optional
      # of an Eigen matrix, copied); the sanitizers check the real thing at run time
      if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
        target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
      endif()
    endif()
  endif()
endfunction()

# peglab_library(<target> <export-name>): a peglab library as the installed package sees it.
# Shared, so that one copy of the registries and the exception types serves the program and
# every plugin it loads (a static copy in a plugin would have its own). Its include/ folder
# is the public interface in the build tree and in the prefix; the target is installed into
# the peglabTargets export set as peglab::<export-name> (cmake/peglabConfig.cmake.in).
function(peglab_library target export_name)
  get_target_property(type ${target} TYPE)
  if(NOT type STREQUAL "SHARED_LIBRARY")
    message(FATAL_ERROR "peglab_library(${target}): declare it with add_library(${target} SHARED ...)")
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  # INSTALL_RPATH $ORIGIN: a library finds the peglab libraries it needs beside itself (the
  # executable's own RPATH serves only the libraries it links directly)
  set_target_properties(${target} PROPERTIES
    EXPORT_NAME ${export_name}
    INSTALL_RPATH "$ORIGIN"
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  peglab_configure_target(${target})
  install(TARGETS ${target} EXPORT peglabTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
