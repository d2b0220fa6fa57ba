// The raw DART loop: what the dart adapter (backends/dart/src/dart_world.cpp) and
// RolloutRunner do for the peg scene, with nothing in between. Same skeletons in the same
// order (left wall, right wall, floor welded to the world; the peg on a planar joint;
// tasks/peg_insertion defaults) as box prisms of half thickness hw + hh, exact mass and
// inertia, friction 0.3 on each (one shape per body: every pair meets with the same
// surface), zero gravity, DART's own collision detector with a filter that skips fixed
// pairs, Dantzig with PGS as fallback, the adapter's contact constants (erp 0.2, push-out
// capped at 0.1 m/s, cfm 1e-5, no allowance); the world built once and reset in place per
// episode (the adapter's reset). The PD wrench (K = 1, D = 0.5 towards (0, -9, -pi/2)) is
// computed once per control step and written into the planar joint's forces before each of
// the substeps.
#include <dart/collision/CollisionFilter.hpp>
#include <dart/collision/CollisionObject.hpp>
#include <dart/collision/dart/DARTCollisionDetector.hpp>
#include <dart/constraint/BoxedLcpConstraintSolver.hpp>
#include <dart/constraint/ContactConstraint.hpp>
#include <dart/constraint/DantzigBoxedLcpSolver.hpp>
#include <dart/constraint/PgsBoxedLcpSolver.hpp>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/BoxShape.hpp>
#include <dart/dynamics/PlanarJoint.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/dynamics/WeldJoint.hpp>
#include <dart/simulation/World.hpp>

#include <array>
#include <chrono>
#include <memory>
#include <string>

#include "peglab/bench/raw_dart.hpp"

namespace peglab::bench {
namespace {

namespace dd = dart::dynamics;

// tasks/peg_insertion defaults (PegInsertionConfig)
constexpr double kPegLength = 4.0, kPegWidth = 1.0, kPegMass = 0.0625;
constexpr double kFriction = 0.3;
constexpr double kSlotWidth = 1.1, kSlotDepth = 3.0, kSlotFloorY = -11.0, kWallWidth = 5.0;
constexpr double kStartX = 0.0, kStartY = 4.0, kStartTheta = 0.0;
constexpr double kGoal[3] = {0.0, -9.0, -1.5707963267948966};
constexpr int kHorizon = 300;
constexpr double kControlPeriod = 0.02;
constexpr double kStiffness = 1.0, kDamping = 0.5;

/// Skips pairs of fixed bodies, as the adapter's filter does for this scene.
class SkipFixedPairs final : public dart::collision::CollisionFilter {
 public:
  explicit SkipFixedPairs(const dd::ShapeFrame* peg) : peg_(peg) {}
  bool ignoresCollision(const dart::collision::CollisionObject* a,
                        const dart::collision::CollisionObject* b) const override {
    return a->getShapeFrame() != peg_ && b->getShapeFrame() != peg_;
  }

 private:
  const dd::ShapeFrame* peg_;
};

std::shared_ptr<dd::BoxShape> prism(double hw, double hh) {
  return std::make_shared<dd::BoxShape>(Eigen::Vector3d(2.0 * hw, 2.0 * hh, 2.0 * (hw + hh)));
}

dd::ShapeNode* add_shape(dd::BodyNode* node, double hw, double hh) {
  auto* shape = node->createShapeNodeWith<dd::CollisionAspect, dd::DynamicsAspect>(prism(hw, hh));
  shape->getDynamicsAspect()->setFrictionCoeff(std::sqrt(kFriction * kFriction));
  shape->getDynamicsAspect()->setRestitutionCoeff(0.0);
  return shape;
}

}  // namespace

struct RawPegDart::Impl {
  Impl() {
    using namespace dart::constraint;
    ContactConstraint::setErrorReductionParameter(0.2);
    ContactConstraint::setMaxErrorReductionVelocity(0.1);
    ContactConstraint::setConstraintForceMixing(1e-5);
    ContactConstraint::setErrorAllowance(0.0);
    world = dart::simulation::World::create("raw");
    world->setGravity(Eigen::Vector3d::Zero());
    auto solver = std::make_unique<BoxedLcpConstraintSolver>(
        std::make_shared<DantzigBoxedLcpSolver>(), std::make_shared<PgsBoxedLcpSolver>());
    solver->setCollisionDetector(dart::collision::DARTCollisionDetector::create());
    world->setConstraintSolver(std::move(solver));
    const double half_slot = 0.5 * kSlotWidth;
    const double boxes[3][4] = {{0.5 * kWallWidth, 0.5 * kSlotDepth,
                                 -(half_slot + 0.5 * kWallWidth), kSlotFloorY + 0.5 * kSlotDepth},
                                {0.5 * kWallWidth, 0.5 * kSlotDepth, half_slot + 0.5 * kWallWidth,
                                 kSlotFloorY + 0.5 * kSlotDepth},
                                {half_slot + kWallWidth, 0.5, 0.0, kSlotFloorY - 0.5}};
    for (int i = 0; i < 3; ++i) {
      skeletons[i] = dd::Skeleton::create(std::to_string(i));
      auto pair = skeletons[i]->createJointAndBodyNodePair<dd::WeldJoint>();
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.translation() = Eigen::Vector3d(boxes[i][2], boxes[i][3], 0.0);
      t.linear() = Eigen::AngleAxisd(0.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      pair.first->setTransformFromParentBodyNode(t);
      add_shape(pair.second, boxes[i][0], boxes[i][1]);
    }
    peg = dd::Skeleton::create("3");
    dd::PlanarJoint::Properties joint;
    joint.mName = "plane";
    joint.setXYPlane();
    dd::BodyNode* node = peg->createJointAndBodyNodePair<dd::PlanarJoint>(nullptr, joint).second;
    const double hw = 0.5 * kPegLength, hh = 0.5 * kPegWidth;
    const double inertia = kPegMass * (4.0 * hw * hw + 4.0 * hh * hh) / 12.0;
    node->setMass(kPegMass);
    node->setMomentOfInertia(inertia, inertia, inertia);
    const dd::ShapeNode* peg_shape = add_shape(node, hw, hh);
    skeletons[3] = peg;
    world->getConstraintSolver()->getCollisionOption().collisionFilter =
        std::make_shared<SkipFixedPairs>(peg_shape);
    for (const dd::SkeletonPtr& s : skeletons) world->addSkeleton(s);
  }

  void start() {
    for (const dd::SkeletonPtr& s : skeletons) {
      if (s == peg) {
        const double q[3] = {kStartX, kStartY, kStartTheta};
        for (std::size_t k = 0; k < 3; ++k) {
          s->setPosition(k, q[k]);
          s->setVelocity(k, 0.0);
          s->setAcceleration(k, 0.0);
          s->setForce(k, 0.0);
        }
      }
      s->clearExternalForces();
      s->clearConstraintImpulses();
    }
    world->reset();
  }

  void episode(double* final_state) {
    start();
    const double dt = kControlPeriod / substeps;
    if (dt != world->getTimeStep()) world->setTimeStep(dt);
    double s[6] = {};
    for (int t = 0; t < kHorizon; ++t) {
      for (std::size_t k = 0; k < 3; ++k) {
        s[k] = peg->getPosition(k);
        s[k + 3] = peg->getVelocity(k);
      }
      double a[3];
      for (int d = 0; d < 3; ++d) a[d] = -kStiffness * (s[d] - kGoal[d]) - kDamping * s[d + 3];
      for (int k = 0; k < substeps; ++k) {
        for (std::size_t d = 0; d < 3; ++d) peg->setForce(d, a[d]);
        world->step(true);  // clears the forces
      }
    }
    if (final_state != nullptr) {
      for (std::size_t k = 0; k < 3; ++k) {
        final_state[k] = peg->getPosition(k);
        final_state[k + 3] = peg->getVelocity(k);
      }
    }
  }

  int substeps = 32;
  std::shared_ptr<dart::simulation::World> world;
  std::array<dd::SkeletonPtr, 4> skeletons;
  dd::SkeletonPtr peg;
};

RawPegDart::RawPegDart(int substeps) : impl_(std::make_unique<Impl>()) {
  impl_->substeps = substeps;
}
RawPegDart::~RawPegDart() = default;

double RawPegDart::run(int episodes, double* final_state) {
  const auto start = std::chrono::steady_clock::now();
  for (int e = 0; e < episodes; ++e) impl_->episode(e + 1 == episodes ? final_state : nullptr);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace peglab::bench
