#pragma once
// The seed report's task: a rectangular peg, pushed by (Fx, Fy, torque) on a
// frictionless table (zero gravity, seen from above), must end in a slot slightly wider
// than itself. All geometry and episode settings are task parameters (see
// peg_insertion_params()); the defaults are DESIGN §3's, measured in docs/task.md "Calibration".

#include "peglab/core/task.hpp"

namespace peglab {

struct PegInsertionConfig {
  double peg_length = 4.0;  ///< [m], along the peg's x axis
  double peg_width = 1.0;   ///< [m]
  /// [kg]; 1/16 so that the seed's PD gains (K = 1, D = 0.5) damp the translation
  /// critically (D^2 = 4 K m): see docs/task.md "Calibration"
  double peg_mass = 0.0625;
  double peg_friction = 0.3;    ///< Coulomb coefficient of the peg
  double wall_friction = 0.3;   ///< Coulomb coefficient of the slot walls and floor
  double restitution = 0.0;     ///< of every body
  double slot_width = 1.1;      ///< [m] inner width of the slot
  double slot_depth = 3.0;      ///< [m] from the slot's floor to its mouth
  double slot_floor_y = -11.0;  ///< [m] y of the slot's floor
  double wall_width = 5.0;      ///< [m] width of each wall block beside the slot
  double start_x = 0.0, start_y = 4.0, start_theta = 0.0;                ///< [m, m, rad]
  double goal_x = 0.0, goal_y = -9.0, goal_theta = -1.5707963267948966;  ///< [m, m, rad]
  int horizon = 300;                                                     ///< control steps
  double control_period = 0.02;  ///< [s]; 300 steps = 6 s, the PD settles in about 2 s
  /// physics steps per control step: 32 (dt = 0.625 ms), chosen by the refinement study
  /// (docs/physics-step.md); 4 (dt = 5 ms) is the seed-like coarse step
  int substeps = 32;
  double success_distance = 0.5;  ///< goal-pose distance under which the episode succeeds
  double position_bound = 100.0;  ///< [m] divergence box for |x|, |y|
  double speed_bound = 100.0;     ///< [m/s, rad/s] divergence bound on speeds
};

class PegInsertionTask final : public Task {
 public:
  /// [m/s] the speed the peg typically reaches the wall at: the largest physics step
  /// accepted is clearance / this (10 ms with the default slot)
  static constexpr double kImpactSpeedScale = 5.0;
  /// InputError on an inconsistent geometry or a physics step coarser than the task can
  /// resolve.
  explicit PegInsertionTask(const PegInsertionConfig& config);
  const EpisodeSpec& episode() const override { return episode_; }
  BodyId build(World& world) const override;
  /// success_at(the final state).
  bool success(const Trajectory& rollout) const override;
  /// pose_distance < success_distance and the peg's lower end inside the slot.
  bool success_at(const State& final_state) const;

  const PegInsertionConfig& config() const { return config_; }
  /// The end of the peg's long axis with the smaller y, in world coordinates.
  Vec2 lower_end(const State& s) const;
  /// Whether a point is between the slot walls and below the slot mouth.
  bool inside_slot(Vec2 p) const;
  /// y of the slot's mouth (top of the walls) [m].
  double mouth_y() const { return config_.slot_floor_y + config_.slot_depth; }

 private:
  PegInsertionConfig config_;
  EpisodeSpec episode_;
};

/// The parameter table: names, kinds, defaults, ranges and docs.
std::vector<ParamSpec> peg_insertion_params();
/// A config from validated parameter values.
PegInsertionConfig peg_insertion_config(const ParamSet& params);
/// Registry entry for "peg_insertion"; the same way any task plugin registers.
TaskEntry peg_insertion_task();

}  // namespace peglab
