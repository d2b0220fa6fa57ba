#pragma once
// What one rollout leaves behind: observations, recorded bodies, actions, contacts and the
// policy's per-step records. Tasks read it to test success and to declare costs.

#include <cstddef>
#include <vector>

#include "peglab/core/types.hpp"
#include "peglab/core/world.hpp"

namespace peglab {

struct Trajectory {
  /// The observations s_0 .. s_steps (steps + 1 entries; Task::observe, by default the
  /// actuated body's state): what the policy saw and the seed's costs measure.
  std::vector<State> states;
  /// The recorded bodies' states (the actuated body, then Task::tracked_bodies()), instant by
  /// instant: (steps + 1) x body_count entries, row-major.
  std::vector<State> bodies;
  int body_count = 1;
  std::vector<Action> actions;           ///< a_0 .. a_{steps-1}
  std::vector<double> records;           ///< steps x record_width, row-major
  std::vector<ContactSummary> contacts;  ///< after each control step
  int record_width = 0;
  int steps = 0;          ///< control steps actually run (< horizon if diverged)
  bool diverged = false;  ///< the divergence guard stopped the rollout
  int diverged_at = -1;   ///< control step after which the state was bad

  const State& final_state() const { return states[static_cast<std::size_t>(steps)]; }
  /// Recorded body i (0 = actuated, then the tracked ones in order) at instant t = 0..steps.
  const State& body(int t, int i) const {
    return bodies[static_cast<std::size_t>(t) * static_cast<std::size_t>(body_count) +
                  static_cast<std::size_t>(i)];
  }
  /// Where a policy writes step's record: null when record_width is 0 (Policy::act).
  double* record_slot(int step) {
    return record_width > 0 ? records.data() + static_cast<std::size_t>(step) *
                                                   static_cast<std::size_t>(record_width)
                            : nullptr;
  }
  const double* record(int step) const {
    return records.data() + static_cast<std::size_t>(step) * static_cast<std::size_t>(record_width);
  }
};

}  // namespace peglab
