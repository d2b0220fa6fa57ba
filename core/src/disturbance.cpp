#include "peglab/core/disturbance.hpp"

#include <cmath>
#include <numbers>

#include "peglab/core/errors.hpp"
#include "peglab/core/random.hpp"

namespace peglab {

std::vector<Disturbance> draw_disturbances(const DisturbanceSpec& spec, double magnitude,
                                           int sample, int control_steps, double control_period) {
  RandomStream rng(StreamKey{spec.seed, kDisturbanceStream, static_cast<std::uint64_t>(sample), 0});
  std::vector<Disturbance> out;
  if (spec.kind == DisturbanceKind::noise) {
    if (control_steps <= 0 || !(control_period > 0.0)) {
      throw RunError("execution noise needs the episode's control steps and period");
    }
    for (int t = 0; t < control_steps; ++t) {
      // two normals per step whatever sigma: the same noise path at every magnitude
      const double zx = rng.normal(), zy = rng.normal();
      Disturbance d;
      d.kind = DisturbanceKind::force_pulse;
      d.magnitude = magnitude * std::hypot(zx, zy);
      d.direction = std::atan2(zy, zx);
      d.time = t * control_period;
      d.duration = control_period;
      out.push_back(d);
    }
    return out;
  }
  for (int i = 0; i < spec.count; ++i) {
    Disturbance d;
    d.kind = spec.kind;
    d.magnitude = magnitude;
    d.duration = spec.duration;
    d.at_first_contact = spec.at_first_contact;
    // two draws per disturbance whatever the settings, so that changing one setting does
    // not shift the others' draws
    const double u_direction = rng.uniform();
    const double u_time = rng.uniform();
    d.direction = spec.lateral ? (u_direction < 0.5 ? 0.0 : std::numbers::pi)
                               : 2.0 * std::numbers::pi * u_direction;
    d.time = spec.window_start + (spec.window_end - spec.window_start) * u_time;
    out.push_back(d);
  }
  return out;
}

}  // namespace peglab
