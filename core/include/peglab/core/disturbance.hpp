#pragma once
// Outside forces on the actuated body during an episode, engine-neutral: applied by the
// RolloutRunner through World::apply_wrench, added to the policy's wrench, so that every
// engine sees the same push. Three kinds of draw:
//   impulse      a velocity change dv: the force m dv / dt for one physics step (every
//                engine here integrates v += F dt / m, so the body's velocity jumps by dv);
//   force pulse  a force F held for tau (rounded to whole physics steps, at least one);
//   noise        execution noise: at every control step a force with independent
//                N(0, sigma^2) components along x and y (sigma the magnitude, N), held for
//                that control step - a force pulse per control step.
// A disturbance starts at a time from the episode's start, or a delay after the first
// physics step that ends with a contact of any bodies (event-triggered: seen at
// physics-step resolution, since an impact may end within one control step).

#include <cstdint>
#include <string>
#include <vector>

#include "peglab/core/types.hpp"

namespace peglab {

enum class DisturbanceKind { impulse, force_pulse, noise };

struct Disturbance {
  DisturbanceKind kind = DisturbanceKind::impulse;
  double magnitude = 0.0;  ///< impulse: |dv| [m/s]; force pulse: |F| [N] (noise: drawn as pulses)
  double direction = 0.0;  ///< angle of the push in the plane [rad], 0 along +x
  double time = 0.0;       ///< [s] from the start, or from the first contact when triggered
  bool at_first_contact = false;
  double duration = 0.0;  ///< force pulse: tau [s]
};

/// The distribution disturbances are drawn from (an experiment file's [disturbance]).
struct DisturbanceSpec {
  DisturbanceKind kind = DisturbanceKind::impulse;
  std::vector<double> magnitudes;  ///< the grid of magnitudes studied
  double duration = 0.1;           ///< force pulse: tau [s]
  bool lateral = false;            ///< direction: +-x only (else uniform on the circle)
  bool at_first_contact = false;   ///< timing: after the first contact (else from the start)
  double window_start = 0.0;       ///< the time [s] is uniform in [window_start, window_end]
  double window_end = 0.0;
  int count = 1;           ///< disturbances per episode
  int samples = 20;        ///< episodes per magnitude
  std::uint64_t seed = 1;  ///< of the draws
};

/// The disturbances of episode `sample` at `magnitude`: directions and times drawn from
/// RandomStream({spec.seed, kDisturbanceStream, sample, 0}), independent of the magnitude,
/// the policy and the engine (common random numbers: every curve is paired). Noise needs
/// the episode's control steps and period: one force pulse per control step, its
/// components magnitude z with z ~ N(0, 1) drawn per step (RunError without them).
std::vector<Disturbance> draw_disturbances(const DisturbanceSpec& spec, double magnitude,
                                           int sample, int control_steps = 0,
                                           double control_period = 0.0);

/// The stream id of disturbance draws (StreamKey::run), apart from learners' and rollouts'.
inline constexpr std::uint64_t kDisturbanceStream = 0x6469737475726200ull;  // "disturb"

}  // namespace peglab
