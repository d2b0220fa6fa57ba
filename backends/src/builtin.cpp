#include "peglab/backends/builtin.hpp"

#if PEGLAB_HAVE_BOX2D
#include "peglab/backends/box2d.hpp"
#endif
#if PEGLAB_HAVE_BULLET
#include "peglab/backends/bullet.hpp"
#endif
#if PEGLAB_HAVE_MUJOCO
#include "peglab/backends/mujoco.hpp"
#endif
#if PEGLAB_HAVE_ODE
#include "peglab/backends/ode.hpp"
#endif
#if PEGLAB_HAVE_DART
#include "peglab/backends/dart.hpp"
#endif

namespace peglab {
namespace {

[[maybe_unused]] BackendEntry not_built(std::string name, std::string description,
                                        std::string package, std::string option) {
  BackendEntry e;
  e.name = std::move(name);
  e.description = std::move(description) + " [not built]";
  e.built = false;
  e.missing_hint = "install the Debian package " + package + " and reconfigure with -D" + option +
                   "=ON (then rebuild)";
  return e;
}

}  // namespace

void register_builtin_backends(Registry<BackendEntry>& registry) {
#if PEGLAB_HAVE_BOX2D
  registry.add(box2d_backend());
#else
  registry.add(not_built("box2d", "Box2D 2.4", "libbox2d-dev", "PEGLAB_WITH_BOX2D"));
#endif
#if PEGLAB_HAVE_BULLET
  registry.add(bullet_backend());
#else
  registry.add(not_built("bullet", "Bullet 3 constrained to the plane", "libbullet-dev",
                         "PEGLAB_WITH_BULLET"));
#endif
#if PEGLAB_HAVE_MUJOCO
  registry.add(mujoco_backend());
#else
  registry.add(not_built("mujoco", "MuJoCo 2.2 with slide-x, slide-y, hinge-z joints",
                         "libmujoco-dev (and libqhull-dev)", "PEGLAB_WITH_MUJOCO"));
#endif
#if PEGLAB_HAVE_ODE
  registry.add(ode_backend());
#else
  registry.add(not_built("ode", "ODE 0.16 with Plane2D joints", "libode-dev", "PEGLAB_WITH_ODE"));
#endif
#if PEGLAB_HAVE_DART
  registry.add(dart_backend());
#else
  registry.add(
      not_built("dart", "DART 6.12 with planar joints", "libdart-dev", "PEGLAB_WITH_DART"));
#endif
}

}  // namespace peglab
