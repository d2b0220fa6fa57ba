#pragma once
// The peg-insertion scene of tasks/peg_insertion (its defaults) under the seed's PD
// controller, written directly against Bullet 3.24 (double precision, constrained to the
// plane) with the bullet adapter's settings: the reference loop peglab-bench compares a
// peglab rollout with. No Bullet header and no peglab type is visible from here.

#include <memory>

namespace peglab::bench {

class RawPegBullet {
 public:
  /// substeps: physics steps per control step (the peg task's default 32; 4 is the
  /// seed-like coarse step).
  explicit RawPegBullet(int substeps = 32);
  ~RawPegBullet();
  RawPegBullet(const RawPegBullet&) = delete;
  RawPegBullet& operator=(const RawPegBullet&) = delete;

  /// Runs `episodes` episodes (each rebuilds dispatcher, broadphase, solver, world and
  /// bodies, as the adapter's reset does, then 300 control steps of `substeps` physics steps).
  /// Returns the wall time [s]. If final_state is not null, writes the last episode's final
  /// [x, y, theta, vx, vy, omega] to it.
  double run(int episodes, double* final_state = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace peglab::bench
