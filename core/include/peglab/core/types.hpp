#pragma once
// Plain value types shared by every peglab module. Units: m, kg, s, rad.

#include <Eigen/Core>

namespace peglab {

/// A point or direction in the plane [m].
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

/// Planar pose of a body's centre of mass: position [m] and heading [rad].
/// The heading is unwrapped: it is continuous over an episode, not folded to (-pi, pi].
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// Planar velocity: linear [m/s] of the centre of mass and angular [rad/s].
struct Twist {
  double vx = 0.0;
  double vy = 0.0;
  double omega = 0.0;
};

/// Force [N] at the centre of mass and torque [N m] about it.
struct Wrench {
  double fx = 0.0;
  double fy = 0.0;
  double torque = 0.0;
};

/// State of the controlled body: [x, y, theta, vx, vy, omega].
using State = Eigen::Matrix<double, 6, 1>;
/// Action on the controlled body: [Fx, Fy, torque].
using Action = Eigen::Matrix<double, 3, 1>;

/// Index of the three planar degrees of freedom inside State and Action.
enum class Dof : int { x = 0, y = 1, theta = 2 };
inline constexpr int kDofCount = 3;

inline State make_state(const Pose& p, const Twist& v) {
  State s;
  s << p.x, p.y, p.theta, v.vx, v.vy, v.omega;
  return s;
}

}  // namespace peglab
