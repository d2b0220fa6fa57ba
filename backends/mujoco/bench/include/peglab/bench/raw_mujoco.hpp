#pragma once
// The peg-insertion scene of tasks/peg_insertion (its defaults) under the seed's PD
// controller, written directly against MuJoCo 2.2.2 with the mujoco adapter's model and
// settings: the reference loop peglab-bench compares a peglab rollout with. No MuJoCo
// header and no peglab type is visible from here.

#include <memory>

namespace peglab::bench {

class RawPegMujoco {
 public:
  /// Compiles the model (once; not part of any run()).
  /// substeps: physics steps per control step (the peg task's default 32; 4 is the
  /// seed-like coarse step).
  explicit RawPegMujoco(int substeps = 32);
  ~RawPegMujoco();
  RawPegMujoco(const RawPegMujoco&) = delete;
  RawPegMujoco& operator=(const RawPegMujoco&) = delete;

  /// Runs `episodes` episodes (each mj_resetData plus the initial qpos, as the adapter's
  /// reset does, then 300 control steps of 4 mj_step). Returns the wall time [s]. If
  /// final_state is not null, writes the last episode's final [x, y, theta, vx, vy, omega].
  double run(int episodes, double* final_state = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace peglab::bench
