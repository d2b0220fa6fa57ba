#pragma once
// The peg-insertion scene of tasks/peg_insertion (its defaults) under the seed's PD
// controller, written directly against DART 6.12 (planar joints) with the
// dart adapter's default settings: the reference loop peglab-bench compares a peglab rollout
// with. No DART header and no peglab type is visible from here.

#include <memory>

namespace peglab::bench {

class RawPegDart {
 public:
  /// substeps: physics steps per control step (the peg task's default 32; 4 is the
  /// seed-like coarse step).
  explicit RawPegDart(int substeps = 32);
  ~RawPegDart();
  RawPegDart(const RawPegDart&) = delete;
  RawPegDart& operator=(const RawPegDart&) = delete;

  /// Runs `episodes` episodes (each puts the peg back at its start in place, as the adapter's
  /// reset does, then 300 control steps of `substeps` physics steps). Returns the wall time
  /// [s]. If final_state is not null, writes the last episode's final
  /// [x, y, theta, vx, vy, omega] to it.
  double run(int episodes, double* final_state = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace peglab::bench
