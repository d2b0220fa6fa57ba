# Finds each requested physics engine. A requested engine that is missing is a
# configure error naming the Debian package, never a silent skip.

if(PEGLAB_WITH_BOX2D)
  find_package(box2d 2.4 CONFIG QUIET)
  if(NOT box2d_FOUND)
    message(FATAL_ERROR "PEGLAB_WITH_BOX2D is ON but Box2D 2.4 was not found: "
                        "install the Debian package libbox2d-dev, or configure with -DPEGLAB_WITH_BOX2D=OFF")
  endif()
endif()

if(PEGLAB_WITH_BULLET)
  # Debian ships a float and a double build of Bullet; peglab uses the double one
  # (BulletConfig-float64.cmake) so that contact and pose arithmetic matches the
  # other double-precision engines. CONFIG avoids CMake's own FindBullet.
  find_package(Bullet CONFIG QUIET CONFIGS BulletConfig-float64.cmake)
  if(NOT BULLET_FOUND)
    message(FATAL_ERROR "PEGLAB_WITH_BULLET is ON but Bullet 3 (double precision) was not found: "
                        "install the Debian package libbullet-dev, or configure with -DPEGLAB_WITH_BULLET=OFF")
  endif()
endif()

if(PEGLAB_WITH_MUJOCO)
  find_package(mujoco 2.2 CONFIG QUIET)
  if(NOT mujoco_FOUND)
    message(FATAL_ERROR "PEGLAB_WITH_MUJOCO is ON but MuJoCo 2.2 was not found: install the Debian "
                        "packages libmujoco-dev and libqhull-dev, or configure with -DPEGLAB_WITH_MUJOCO=OFF")
  endif()
endif()

if(PEGLAB_WITH_ODE)
  # ODE has no CMake config; its pkg-config file names the precision (precision=dDOUBLE):
  # the adapter needs the double build (checked again at compile time)
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(PEGLAB_ODE QUIET IMPORTED_TARGET ode>=0.16)
  endif()
  if(NOT PEGLAB_ODE_FOUND)
    message(FATAL_ERROR "PEGLAB_WITH_ODE is ON but ODE 0.16 was not found (pkg-config ode): install "
                        "the Debian packages libode-dev and pkg-config, or configure with "
                        "-DPEGLAB_WITH_ODE=OFF")
  endif()
  pkg_get_variable(_peglab_ode_precision ode precision)
  if(NOT _peglab_ode_precision STREQUAL "dDOUBLE")
    message(FATAL_ERROR "PEGLAB_WITH_ODE is ON but the ODE found is built with "
                        "'${_peglab_ode_precision}', not dDOUBLE: install Debian's libode-dev, or "
                        "configure with -DPEGLAB_WITH_ODE=OFF")
  endif()
endif()

if(PEGLAB_WITH_DART)
  # DART's config gives the targets dart and dart-collision-ode (its ODE collision detector,
  # one of the adapter's choices). dart-collision-bullet is not used: Debian builds it against
  # the single-precision Bullet, which cannot share a process with the double-precision
  # Bullet of the bullet backend (backends/dart/src/dart_world.cpp).
  find_package(DART 6.12 CONFIG QUIET COMPONENTS collision-ode)
  if(NOT DART_FOUND)
    message(FATAL_ERROR "PEGLAB_WITH_DART is ON but DART 6.12 (with its ODE collision component) "
                        "was not found: install the Debian packages libdart-dev and "
                        "libdart-collision-ode-dev, or configure with -DPEGLAB_WITH_DART=OFF")
  endif()
endif()
