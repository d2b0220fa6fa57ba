#include "peglab/core/world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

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

// The ranges every engine simulates without failing an assertion of its own: Box2D (single
// precision) asserts a polygon's area above float epsilon and loses positions beyond ~1e5 m;
// a planar contact task lives well inside them
constexpr double kMinHalfExtent = 1e-3, kMaxHalfExtent = 1e4;  // m
constexpr double kMaxCoordinate = 1e5;                         // m, m/s, rad, rad/s
constexpr double kMaxMass = 1e6;                               // kg
constexpr double kMaxFriction = 1e3;

void validate_body_def(const BodyDef& def) {
  const BoxShape& b = def.shape;
  if (!(b.half_width >= kMinHalfExtent && b.half_width <= kMaxHalfExtent) ||
      !(b.half_height >= kMinHalfExtent && b.half_height <= kMaxHalfExtent)) {
    throw InputError(
        fmt::format("body '{}': box half extents must be in [{:g}, {:g}] m, got {:g} x {:g}",
                    def.name, kMinHalfExtent, kMaxHalfExtent, b.half_width, b.half_height));
  }
  if (def.type == BodyType::dynamic && !(def.mass <= kMaxMass)) {
    throw InputError(fmt::format("body '{}': a mass above {:g} kg is refused", def.name, kMaxMass));
  }
  if (!(def.friction <= kMaxFriction)) {
    throw InputError(
        fmt::format("body '{}': friction above {:g} is refused", def.name, kMaxFriction));
  }
  for (const double v : {def.pose.x, def.pose.y, def.pose.theta, def.velocity.vx, def.velocity.vy,
                         def.velocity.omega}) {
    if (std::abs(v) > kMaxCoordinate) {
      throw InputError(fmt::format("body '{}': initial pose and velocity must be within ±{:g}",
                                   def.name, kMaxCoordinate));
    }
  }
  if (def.type == BodyType::dynamic && !(def.mass > 0.0 && std::isfinite(def.mass))) {
    throw InputError("body '" + def.name + "': a dynamic body needs a finite mass > 0");
  }
  if (!(def.friction >= 0.0 && std::isfinite(def.friction)) ||
      !(def.restitution >= 0.0 && def.restitution <= 1.0)) {
    throw InputError("body '" + def.name +
                     "': friction must be finite and >= 0, restitution in [0, 1]");
  }
  const Pose& p = def.pose;
  const Twist& v = def.velocity;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta) ||
      !std::isfinite(v.vx) || !std::isfinite(v.vy) || !std::isfinite(v.omega)) {
    throw InputError("body '" + def.name + "': initial pose and velocity must be finite");
  }
}

std::unique_ptr<World> BackendEntry::create(const ParamSet& values) const {
  if (!built || !make) {
    throw InputError("backend '" + name + "' was not built into this peglab: " + missing_hint);
  }
  return make(values);
}

double box_overlap(const BodyDef& a, const BodyDef& b) {
  const double dx = b.pose.x - a.pose.x, dy = b.pose.y - a.pose.y;
  double least = std::numeric_limits<double>::infinity();
  for (const BodyDef* owner : {&a, &b}) {
    for (int side = 0; side < 2; ++side) {
      // a side normal of owner: its body x axis, then its body y axis
      const double angle = owner->pose.theta + (side == 0 ? 0.0 : std::acos(-1.0) / 2);
      const double ux = std::cos(angle), uy = std::sin(angle);
      const auto reach = [&](const BodyDef& d) {
        const double c = std::cos(d.pose.theta), s = std::sin(d.pose.theta);
        return d.shape.half_width * std::abs(c * ux + s * uy) +
               d.shape.half_height * std::abs(-s * ux + c * uy);
      };
      least = std::min(least, reach(a) + reach(b) - std::abs(dx * ux + dy * uy));
    }
  }
  return least;
}

}  // namespace peglab
