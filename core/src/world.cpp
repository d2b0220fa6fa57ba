#include "peglab/core/world.hpp"

#include <cmath>

#include "peglab/core/backend.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/core/task.hpp"

namespace peglab {

double box_inertia(const BoxShape& shape, double mass) {
  const double w = 2.0 * shape.half_width;
  const double h = 2.0 * shape.half_height;
  return mass * (w * w + h * h) / 12.0;
}

double combined_friction(double friction_a, double friction_b) {
  return std::sqrt(friction_a * friction_b);
}

std::unique_ptr<World> BackendEntry::create(const ParamSet& values) const {
  if (!built || !make) {
    throw InputError("backend '" + name + "' was not built into this peglab: " + missing_hint);
  }
  return make(values);
}

double Task::pose_distance(const State& s) const {
  return (s.head<3>() - episode().goal.head<3>()).norm();
}

}  // namespace peglab
