# peglab::backend_bullet - the Bullet 3.24 adapter (double precision), registered as "bullet".
#
# Bullet's config file (found in cmake/PeglabEngines.cmake) sets variables only: no
# imported targets, paths relative to BULLET_ROOT_DIR, and a library list naming
# BulletInverseDynamics, which libbullet-dev does not ship. So the three libraries the
# adapter needs are located here, in their double-precision (-float64) build, and the
# headers are compiled with BT_USE_DOUBLE_PRECISION to match them. No Bullet type
# appears in the public header, so all of this stays PRIVATE.
set(_peglab_bullet_root "${BULLET_ROOT_DIR}")
if(NOT _peglab_bullet_root)
  set(_peglab_bullet_root /usr)
endif()
set(_peglab_bullet_include "${_peglab_bullet_root}/${BULLET_INCLUDE_DIRS}")
if(NOT BULLET_INCLUDE_DIRS OR NOT EXISTS "${_peglab_bullet_include}/btBulletDynamicsCommon.h")
  set(_peglab_bullet_include "${_peglab_bullet_root}/include/bullet")
endif()

set(_peglab_bullet_libs)
foreach(lib BulletDynamics BulletCollision LinearMath)
  find_library(PEGLAB_BULLET_${lib}_LIBRARY NAMES ${lib}-float64
               HINTS "${_peglab_bullet_root}/${BULLET_LIBRARY_DIRS}"
                     "${_peglab_bullet_root}/lib/x86_64-linux-gnu" "${_peglab_bullet_root}/lib")
  if(NOT PEGLAB_BULLET_${lib}_LIBRARY)
    message(FATAL_ERROR "PEGLAB_WITH_BULLET is ON but lib${lib}-float64 was not found: install the "
                        "Debian package libbullet-dev, or configure with -DPEGLAB_WITH_BULLET=OFF")
  endif()
  list(APPEND _peglab_bullet_libs "${PEGLAB_BULLET_${lib}_LIBRARY}")
endforeach()

add_library(peglab_backend_bullet SHARED src/bullet_world.cpp)
add_library(peglab::backend_bullet ALIAS peglab_backend_bullet)
# SYSTEM: Bullet's own headers are not warning-clean under -Wall -Wextra -Wpedantic.
target_include_directories(peglab_backend_bullet SYSTEM PRIVATE "${_peglab_bullet_include}")
target_compile_definitions(peglab_backend_bullet PRIVATE BT_USE_DOUBLE_PRECISION)
# Dynamics before Collision before LinearMath: the order static linking needs.
target_link_libraries(peglab_backend_bullet PUBLIC peglab::core PRIVATE ${_peglab_bullet_libs})
peglab_library(peglab_backend_bullet backend_bullet)

# The raw engine loop that peglab-bench compares peglab's rollouts with (bench/).
if(PEGLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
