#pragma once
// The peg-insertion scene of tasks/peg_insertion (its defaults) under the seed's PD
// controller, written directly against Box2D 2.4.1 with the box2d adapter's settings:
// the reference loop peglab-bench compares a peglab rollout with. No Box2D header and no
// peglab type is visible from here.

#include <memory>

namespace peglab::bench {

class RawPegBox2d {
 public:
  /// substeps: physics steps per control step (the peg task's default 32; 4 is the
  /// seed-like coarse step).
  explicit RawPegBox2d(int substeps = 32);
  ~RawPegBox2d();
  RawPegBox2d(const RawPegBox2d&) = delete;
  RawPegBox2d& operator=(const RawPegBox2d&) = delete;

  /// Runs `episodes` episodes (each builds the scene afresh, as the adapter's reset does,
  /// then 300 control steps of `substeps` physics steps). Returns the wall time [s]. If final_state
  /// is not null, writes the last episode's final [x, y, theta, vx, vy, omega] to it.
  double run(int episodes, double* final_state = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace peglab::bench
