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
