// The raw Bullet loop: what the bullet adapter (backends/bullet/src/bullet_world.cpp) and
// RolloutRunner do for the peg scene, with nothing in between. Same bodies in the same
// order (left wall, right wall, floor, peg; tasks/peg_insertion defaults) as prisms of
// half thickness hw + hh, exact mass and inertia, friction sqrt(f) per body (Bullet's
// product then gives sqrt(f1 f2)), linear factor (1, 1, 0), angular factor (0, 0, 1), no
// gyroscopic term, no deactivation; 256-entry pools in a collision configuration kept
// across episodes, a contact breaking threshold of 1e-4 m on every manifold, 20 iterations, erp
// 0.2, split impulse for every penetration with its whole turn (turn erp 1), no warm starting;
// everything else rebuilt per episode
// (the adapter's reset); stepSimulation(dt, 0); the PD wrench (K = 1, D = 0.5 towards
// (0, -9, -pi/2)) computed once per control step from the heading atan2(R10, R00) and
// applied before each of the substeps.
#include <btBulletDynamicsCommon.h>

#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>

#include "peglab/bench/raw_bullet.hpp"

namespace peglab::bench {
namespace {

static_assert(sizeof(btScalar) == sizeof(double), "the raw loop needs Bullet's double build");

// tasks/peg_insertion defaults (PegInsertionConfig)
constexpr double kPegLength = 4.0, kPegWidth = 1.0, kPegMass = 0.0625;
constexpr double kFriction = 0.3, kRestitution = 0.0;
constexpr double kSlotWidth = 1.1, kSlotDepth = 3.0, kSlotFloorY = -11.0, kWallWidth = 5.0;
constexpr double kStartX = 0.0, kStartY = 4.0, kStartTheta = 0.0;
constexpr double kGoal[3] = {0.0, -9.0, -1.5707963267948966};
constexpr int kHorizon = 300;
constexpr double kControlPeriod = 0.02;
constexpr double kStiffness = 1.0, kDamping = 0.5;
// the adapter's defaults
constexpr int kPoolSize = 256;
constexpr int kSolverIterations = 20;
constexpr double kErp = 0.2, kTurnErp = 1.0;

struct Box {
  bool dynamic;
  double hw, hh, x, y, theta;
};

// the adapter's contact_breaking_threshold, 1e-4 m
class Dispatcher final : public btCollisionDispatcher {
 public:
  using btCollisionDispatcher::btCollisionDispatcher;
  btPersistentManifold* getNewManifold(const btCollisionObject* a,
                                       const btCollisionObject* b) override {
    btPersistentManifold* m = btCollisionDispatcher::getNewManifold(a, b);
    m->setContactBreakingThreshold(1e-4);
    return m;
  }
};

}  // namespace

struct RawPegBullet::Impl {
  Impl() {
    btDefaultCollisionConstructionInfo pools;
    pools.m_defaultMaxPersistentManifoldPoolSize = kPoolSize;
    pools.m_defaultMaxCollisionAlgorithmPoolSize = kPoolSize;
    configuration = std::make_unique<btDefaultCollisionConfiguration>(pools);
    const double half_slot = 0.5 * kSlotWidth;
    boxes = {{
        {false, 0.5 * kWallWidth, 0.5 * kSlotDepth, -1.0 * (half_slot + 0.5 * kWallWidth),
         kSlotFloorY + 0.5 * kSlotDepth, 0.0},
        {false, 0.5 * kWallWidth, 0.5 * kSlotDepth, 1.0 * (half_slot + 0.5 * kWallWidth),
         kSlotFloorY + 0.5 * kSlotDepth, 0.0},
        {false, half_slot + kWallWidth, 0.5, 0.0, kSlotFloorY - 0.5, 0.0},
        {true, 0.5 * kPegLength, 0.5 * kPegWidth, kStartX, kStartY, kStartTheta},
    }};
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const Box& b = boxes[i];
      shapes[i] = std::make_unique<btBoxShape>(btVector3(b.hw, b.hh, b.hw + b.hh));
    }
  }

  // the adapter's solver settings, and no gravity
  static void configure(btDiscreteDynamicsWorld& world) {
    btContactSolverInfo& info = world.getSolverInfo();
    info.m_numIterations = kSolverIterations;
    info.m_erp = kErp;
    info.m_erp2 = kErp;
    info.m_splitImpulseTurnErp = kTurnErp;
    info.m_splitImpulse = 1;
    info.m_splitImpulsePenetrationThreshold = -0.0;
    info.m_warmstartingFactor = 0.0;
    world.setGravity(btVector3(0.0, 0.0, 0.0));
  }

  // box i as the adapter builds it: the peg held in the plane, never asleep
  std::unique_ptr<btRigidBody> make_body(std::size_t i) const {
    const Box& b = boxes[i];
    const double mass = b.dynamic ? kPegMass : 0.0;
    const double w = 2.0 * b.hw, h = 2.0 * b.hh;
    const double inertia = b.dynamic ? kPegMass * (w * w + h * h) / 12.0 : 0.0;
    btTransform start;
    start.setIdentity();
    start.setOrigin(btVector3(b.x, b.y, 0.0));
    start.setRotation(btQuaternion(btVector3(0.0, 0.0, 1.0), b.theta));
    btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, shapes[i].get(),
                                                btVector3(inertia, inertia, inertia));
    ci.m_startWorldTransform = start;
    ci.m_friction = std::sqrt(kFriction);
    ci.m_restitution = std::sqrt(kRestitution);
    ci.m_linearDamping = 0.0;
    ci.m_angularDamping = 0.0;
    auto body = std::make_unique<btRigidBody>(ci);
    body->setUserIndex(static_cast<int>(i));
    body->setActivationState(DISABLE_DEACTIVATION);
    if (b.dynamic) {
      body->setLinearFactor(btVector3(1.0, 1.0, 0.0));
      body->setAngularFactor(btVector3(0.0, 0.0, 1.0));
      body->setFlags(body->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
      body->setLinearVelocity(btVector3(0.0, 0.0, 0.0));
      body->setAngularVelocity(btVector3(0.0, 0.0, 0.0));
    }
    return body;
  }

  void episode(double* final_state) {
    // declared in this order so that the world goes first (removing the bodies), then the
    // bodies, solver, broadphase and dispatcher (the adapter's Engine)
    Dispatcher dispatcher(configuration.get());
    dispatcher.setDispatcherFlags(
        dispatcher.getDispatcherFlags() &
        ~btCollisionDispatcher::CD_USE_RELATIVE_CONTACT_BREAKING_THRESHOLD);
    btDbvtBroadphase broadphase;
    btSequentialImpulseConstraintSolver solver;
    std::array<std::unique_ptr<btRigidBody>, 4> bodies;
    btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, configuration.get());
    configure(world);
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      bodies[i] = make_body(i);
      world.addRigidBody(bodies[i].get());
    }
    btRigidBody& peg = *bodies[3];

    // heading: atan2 of the rotation matrix, unwrapped from the initial angle
    auto wrapped = [&peg] {
      const btMatrix3x3& r = peg.getWorldTransform().getBasis();
      return std::atan2(r[1][0], r[0][0]);
    };
    const double wrapped0 = wrapped();
    double last = wrapped0, turns = 0.0;
    auto heading = [&] {
      const double w = wrapped();
      if (w - last > std::numbers::pi) {
        turns -= 1.0;
      } else if (w - last < -std::numbers::pi) {
        turns += 1.0;
      }
      last = w;
      return kStartTheta + (w - wrapped0) + 2.0 * std::numbers::pi * turns;
    };

    const double dt = kControlPeriod / substeps;
    double s[6] = {};
    auto observe = [&] {
      const btVector3& p = peg.getWorldTransform().getOrigin();
      const btVector3& v = peg.getLinearVelocity();
      s[0] = p.x(), s[1] = p.y(), s[2] = heading();
      s[3] = v.x(), s[4] = v.y(), s[5] = peg.getAngularVelocity().z();
    };
    for (int t = 0; t < kHorizon; ++t) {
      observe();
      double a[3];
      for (int d = 0; d < 3; ++d) a[d] = -kStiffness * (s[d] - kGoal[d]) - kDamping * s[d + 3];
      const btVector3 force(a[0], a[1], 0.0), torque(0.0, 0.0, a[2]);
      for (int k = 0; k < substeps; ++k) {
        peg.applyCentralForce(force);  // stepSimulation clears forces at its end
        peg.applyTorque(torque);
        world.stepSimulation(dt, 0);
      }
    }
    if (final_state != nullptr) {
      observe();
      for (int i = 0; i < 6; ++i) final_state[i] = s[i];
    }
  }

  int substeps = 32;
  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  std::array<Box, 4> boxes{};
  std::array<std::unique_ptr<btBoxShape>, 4> shapes;
};

RawPegBullet::RawPegBullet(int substeps) : impl_(std::make_unique<Impl>()) {
  impl_->substeps = substeps;
}
RawPegBullet::~RawPegBullet() = default;

double RawPegBullet::run(int episodes, double* final_state) {
  const auto start = std::chrono::steady_clock::now();
  for (int e = 0; e < episodes; ++e) impl_->episode(e + 1 == episodes ? final_state : nullptr);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace peglab::bench
