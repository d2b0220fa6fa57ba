// The raw Box2D loop: what the box2d adapter (backends/box2d/src/box2d_world.cpp) and
// RolloutRunner do for the peg scene, with nothing in between. Same bodies in the same
// order (left wall, right wall, floor, peg; tasks/peg_insertion defaults) as sharp
// polygons (corner radius 0), exact mass and inertia via SetMassData, sleeping and
// continuous collision off, a new b2World per episode (the adapter's reset), 8 velocity
// and 3 position iterations, and the PD wrench (K = 1, D = 0.5 towards (0, -9, -pi/2))
// computed once per control step and applied before each of the substeps.
#include <box2d/box2d.h>

#include <chrono>

#include "peglab/bench/raw_box2d.hpp"

namespace peglab::bench {
namespace {

// tasks/peg_insertion defaults (PegInsertionConfig)
constexpr double kPegLength = 4.0, kPegWidth = 1.0, kPegMass = 0.0625;
constexpr double kFriction = 0.3, kRestitution = 0.0;
constexpr double kSlotWidth = 1.1, kSlotDepth = 3.0, kSlotFloorY = -11.0, kWallWidth = 5.0;
constexpr double kStartX = 0.0, kStartY = 4.0, kStartTheta = 0.0;
constexpr double kGoal[3] = {0.0, -9.0, -1.5707963267948966};
constexpr int kHorizon = 300;
constexpr double kControlPeriod = 0.02;
// the seed's PD gains (PdPolicy) and the adapter's default iterations
constexpr double kStiffness = 1.0, kDamping = 0.5;
constexpr int kVelocityIterations = 8, kPositionIterations = 3;

b2Body* add_box(b2World& world, bool dynamic, double hw, double hh, double x, double y,
                double theta) {
  b2BodyDef bd;
  bd.type = dynamic ? b2_dynamicBody : b2_staticBody;
  bd.position.Set(static_cast<float>(x), static_cast<float>(y));
  bd.angle = static_cast<float>(theta);
  bd.allowSleep = false;
  b2Body* body = world.CreateBody(&bd);
  b2PolygonShape shape;
  // sharp, as the adapter's default corner_radius 0
  shape.SetAsBox(static_cast<float>(hw), static_cast<float>(hh));
  shape.m_radius = 0.0f;
  b2FixtureDef fd;
  fd.shape = &shape;
  fd.density = 1.0f;
  fd.friction = static_cast<float>(kFriction);
  fd.restitution = static_cast<float>(kRestitution);
  body->CreateFixture(&fd);
  if (dynamic) {
    const double w = 2.0 * hw, h = 2.0 * hh;
    b2MassData mass;
    mass.mass = static_cast<float>(kPegMass);
    mass.center.SetZero();
    mass.I = static_cast<float>(kPegMass * (w * w + h * h) / 12.0);
    body->SetMassData(&mass);
  }
  return body;
}

}  // namespace

struct RawPegBox2d::Impl {
  int substeps = 32;
  void episode(double* final_state) {
    b2World world(b2Vec2(0.0f, 0.0f));
    world.SetAllowSleeping(false);
    world.SetContinuousPhysics(false);
    const double half_slot = 0.5 * kSlotWidth;
    for (double side : {-1.0, 1.0}) {
      add_box(world, false, 0.5 * kWallWidth, 0.5 * kSlotDepth,
              side * (half_slot + 0.5 * kWallWidth), kSlotFloorY + 0.5 * kSlotDepth, 0.0);
    }
    add_box(world, false, half_slot + kWallWidth, 0.5, 0.0, kSlotFloorY - 0.5, 0.0);
    b2Body* peg =
        add_box(world, true, 0.5 * kPegLength, 0.5 * kPegWidth, kStartX, kStartY, kStartTheta);

    const float dt = static_cast<float>(kControlPeriod / substeps);
    double s[6] = {};
    for (int t = 0; t < kHorizon; ++t) {
      const b2Vec2 p = peg->GetPosition();
      const b2Vec2 v = peg->GetLinearVelocity();
      s[0] = p.x, s[1] = p.y, s[2] = peg->GetAngle();
      s[3] = v.x, s[4] = v.y, s[5] = peg->GetAngularVelocity();
      double a[3];
      for (int d = 0; d < 3; ++d) a[d] = -kStiffness * (s[d] - kGoal[d]) - kDamping * s[d + 3];
      const b2Vec2 force(static_cast<float>(a[0]), static_cast<float>(a[1]));
      const float torque = static_cast<float>(a[2]);
      for (int k = 0; k < substeps; ++k) {
        peg->ApplyForceToCenter(force, true);  // Box2D clears forces after each Step
        peg->ApplyTorque(torque, true);
        world.Step(dt, kVelocityIterations, kPositionIterations);
      }
    }
    if (final_state != nullptr) {
      const b2Vec2 p = peg->GetPosition();
      const b2Vec2 v = peg->GetLinearVelocity();
      const double f[6] = {p.x, p.y, peg->GetAngle(), v.x, v.y, peg->GetAngularVelocity()};
      for (int i = 0; i < 6; ++i) final_state[i] = f[i];
    }
  }
};

RawPegBox2d::RawPegBox2d(int substeps) : impl_(std::make_unique<Impl>()) {
  impl_->substeps = substeps;
}
RawPegBox2d::~RawPegBox2d() = default;

double RawPegBox2d::run(int episodes, double* final_state) {
  const auto start = std::chrono::steady_clock::now();
  for (int e = 0; e < episodes; ++e) impl_->episode(e + 1 == episodes ? final_state : nullptr);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace peglab::bench
