// DART 6.12 adapter.
//
// DART is a 3-D articulated-body engine; the adapter makes it a planar world:
// - Model. add_body() only stores the BodyDef. On the first apply_wrench() or step() the
//   DART world is built from the definitions; from then on the body list is frozen
//   (add_body() is an InputError, as in the MuJoCo adapter: World wants every body before
//   the first step). Until then pose()/velocity() return the definitions.
// - Bodies. A dynamic body is a Skeleton whose root joint is a PlanarJoint in the XY plane:
//   its generalised coordinates are (x, y, theta), translations in the world frame then the
//   rotation about z, so the pose is read straight from them (theta unwrapped by
//   construction; reduced coordinates: no drift off the plane, nothing to re-project) and
//   the generalised force is exactly (Fx, Fy, torque) at the centre. The body's mass and
//   inertia are given: mass from BodyDef, moments (I, I, I) with I = box_inertia() (x and y
//   act on no degree of freedom), so the mass matrix is diag(m, m, I). A fixed body is a
//   Skeleton welded to the world at its pose. Every box is a BoxShape prism of z half
//   thickness hw + hh (as in the Bullet and ODE adapters: larger than any in-plane overlap,
//   so box-box never chooses a z face).
// - Integration. World::step is semi-implicit Euler: velocities from forces, then the
//   constraint impulses, then positions from the new velocities. Collision detection runs
//   inside the step at the poses it starts from (as Box2D, MuJoCo and ODE do).
// - Forces. apply_wrench accumulates in the adapter (no allocation) and is written into the
//   joint's generalised forces just before World::step, which clears them (step(true)):
//   a wrench holds for exactly one step. Ignored on a fixed body.
// - Gravity is zero unless set (DART's default is -9.81 along z); DART has no sleeping.
// - Friction. DART combines two shapes' coefficients with min(f1, f2); peglab's rule is
//   sqrt(f1 f2), which no per-body value can give through a min. So every body carries one
//   collision shape per distinct surface it meets (a "proxy": the same box, with friction
//   mu = combined_friction(f1, f2) of that pair and restitution sqrt(e), e = sqrt(r1 r2)),
//   and a collision filter lets a pair of bodies collide only through their proxies for each
//   other: min(mu, mu) = mu, e = sqrt(e) sqrt(e). When every body has the same coefficients
//   (every peglab task), each body has exactly one shape. DART treats mu < 1e-3 as
//   frictionless and applies restitution only above 0.1 m/s of approach (its constants).
//   Its friction is a boxed LCP with |f_t| <= mu f_n along each of two tangents; for an
//   in-plane normal the first is in the plane and the second is z, which moves no degree
//   of freedom: exact Coulomb friction in the plane.
// - Penetration. A contact asks for a separating velocity erp (depth - error_allowance) / dt,
//   capped at max_error_reduction_velocity (Baumgarte, like ODE: it survives as a small
//   bounce); cfm softens every row. These four are static members of DART's
//   ContactConstraint, so one value holds for the whole process: the adapter sets them when
//   the first live world is made, and refuses (InputError) a world that needs other values
//   while a world with the first ones is alive. Defaults and why: dart_backend().
// - Collision detector (collision_detector): DART's own (default), FCL with its analytic
//   primitives or with boxes as meshes (DART's default detector and mode), or ODE's. All
//   four find a box-box contact with a descendant of ODE's dBoxBox except FCL's mesh mode.
//   Bullet's is not offered: Debian's dart-collision-bullet links the single-precision
//   Bullet libraries, which export the same symbols as the double-precision ones the bullet
//   backend links into the same process.
// - Contacts are those DART solved in the last step: each planar point comes twice from
//   box-box (at +z and -z); the pair is reported as one point (same bodies, same x, y
//   within 1e-7 m), impulses summed, deepest penetration kept. normal_impulse is DART's
//   contact force along the normal times dt (the force DART stores is the impulse / dt).
//   normal: from body_a to body_b (DART's points from object 2 to object 1). None before
//   the first step or after reset().
// - Solver (lcp_solver): Dantzig's pivoting boxed LCP with projected Gauss-Seidel as the
//   fallback when it fails (DART's default), Dantzig alone, or PGS alone (30 sweeps, rows in
//   their order). No warm starting; no random numbers. The fallback is needed: on the PD
//   peg Dantzig returns NaN on 8% of the contact steps (692 of about 8,500 at 32 substeps,
//   114 of 1,060 at 4, 5,672 of 67,800 at 256), and alone DART then sets those impulses to
//   zero ("The solution of LCP includes NAN values"): the jam then ends 0.008 m/rad off,
//   still moving at 0.02 m/s. PGS alone ends 0.0011 from the default, at rest.
// - Threads. DART's frame tree has one process-wide root, Frame::World(), whose child sets
//   every Skeleton's root body joins and leaves: building or destroying worlds on two threads
//   at once races on them (the crashes users report). Every structural change (building,
//   rebuilding, destroying a world) therefore runs under one process-wide mutex; stepping
//   and in-place resets change no shared state and run in parallel.
// - reset(). With DART's collision detector (brute force over its objects, no cache) the
//   state is the skeletons' positions, velocities, forces and impulses, set back in place:
//   the replay is bit-identical, as a fresh world is. The other detectors keep broadphase
//   state (FCL's dynamic AABB tree) that decides the order of contacts, so their worlds are
//   rebuilt.
// - Divergence. A non-finite pose or velocity after a step stops the world: it is not stepped
//   again until reset(), and the rollout sees the NaN state and flags it.
#include <dart/collision/CollisionFilter.hpp>
#include <dart/collision/CollisionObject.hpp>
#include <dart/collision/dart/DARTCollisionDetector.hpp>
#include <dart/collision/fcl/FCLCollisionDetector.hpp>
#include <dart/collision/ode/OdeCollisionDetector.hpp>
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

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "peglab/backends/dart.hpp"
#include "peglab/core/errors.hpp"

namespace peglab {
namespace {

namespace dd = dart::dynamics;
namespace dc = dart::collision;

constexpr double kTwinTolerance = 1e-7;  // [m] two contact points closer than this are one

enum class Detector : int { dart = 0, fcl = 1, fcl_mesh = 2, ode = 3 };
enum class Lcp : int { dantzig_pgs = 0, dantzig = 1, pgs = 2 };

/// ContactConstraint's static settings: one value for the whole process.
struct ContactConstants {
  double erp = 0.0;
  double max_erv = 0.0;
  double cfm = 0.0;
  double error_allowance = 0.0;
  bool operator==(const ContactConstants&) const = default;
};

// The defaults, measured on the PD peg at the default step (32 substeps; it jams at the slot
// mouth, at rest) and a 1 kg box hitting a wall at 2 m/s (settings_test.cpp):
// - detector: DART's own ends the jam at (-1.23105, -7.09012, -0.47273), at rest; ODE's (the
//   same box-box algorithm) within 2e-4 of it, at rest; FCL's primitives within 4e-4 but still
//   creeping at 9e-4 m/s (and it prints a warning for every world); FCL's meshes (DART's own
//   default) 0.025 off and still moving at 0.09 m/s. Box2D ends at (-1.22786, -7.08998,
//   -0.47456).
// - erp 0.2 with the push-out capped at 0.1 m/s, as the ode adapter: a 2 m/s impact rebounds
//   at exactly the cap (uncapped: 0.15, 0.29, 0.34 m/s at dt 10, 5, 0.625 ms; Box2D and Bullet
//   0, MuJoCo 0.19-0.30). DART's own 0.01 and 1e-3 m/s change the PD jam by 6e-4, the edge
//   case by 0.0021 and the forcing not in 4 digits, but take 7 s to remove the 7 mm overlap
//   of that impact at dt 10 ms. cfm and the allowance are DART's.
struct DartSettings {
  Detector detector = Detector::dart;
  Lcp lcp = Lcp::dantzig_pgs;
  ContactConstants constants{0.2, 0.1, 1e-5, 0.0};
};

const Capabilities kDartCapabilities{
    .reports_penetration = true,
    .exact_reset = true,
    .double_precision = true,
    .contact_skin = 0.0,
    .position_tolerance = 1e-3,
    .contact_model =
        "boxed LCP (Dantzig, PGS fallback), double, planar joints, box-box "
        "contacts, Coulomb friction; Baumgarte push-out capped",
};

/// Serialises every change to DART's frame tree (building and destroying worlds).
std::mutex& structure_mutex() {
  static std::mutex mutex;
  return mutex;
}

/// Holds ContactConstraint's static settings for as long as some world uses them.
class ConstantsLease {
 public:
  explicit ConstantsLease(const ContactConstants& wanted) {
    std::lock_guard<std::mutex> lock(mutex());
    if (live() > 0 && !(wanted == current())) {
      const ContactConstants& c = current();
      throw InputError(
          "dart: erp, max_error_reduction_velocity, cfm and error_allowance are process-wide "
          "in DART (static in ContactConstraint), and a live dart world uses erp " +
          std::to_string(c.erp) + ", max_error_reduction_velocity " + std::to_string(c.max_erv) +
          ", cfm " + std::to_string(c.cfm) + ", error_allowance " +
          std::to_string(c.error_allowance) +
          ": every dart world alive at the same time needs the same values");
    }
    if (live() == 0) {
      dart::constraint::ContactConstraint::setErrorReductionParameter(wanted.erp);
      dart::constraint::ContactConstraint::setMaxErrorReductionVelocity(wanted.max_erv);
      dart::constraint::ContactConstraint::setConstraintForceMixing(wanted.cfm);
      dart::constraint::ContactConstraint::setErrorAllowance(wanted.error_allowance);
      current() = wanted;
    }
    ++live();
  }
  ~ConstantsLease() {
    std::lock_guard<std::mutex> lock(mutex());
    --live();
  }
  ConstantsLease(const ConstantsLease&) = delete;
  ConstantsLease& operator=(const ConstantsLease&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static int& live() {
    static int n = 0;
    return n;
  }
  static ContactConstants& current() {
    static ContactConstants c;
    return c;
  }
};

/// The surface two bodies meet with: peglab's friction and restitution rules.
struct Surface {
  double friction = 0.0;
  double restitution = 0.0;
  bool operator==(const Surface&) const = default;
};

Surface surface_between(const BodyDef& a, const BodyDef& b) {
  return Surface{combined_friction(a.friction, b.friction),
                 std::sqrt(a.restitution * b.restitution)};
}

/// One collision shape of a body, for the partners it meets with `surface`.
struct Proxy {
  std::uint32_t body = 0;
  Surface surface{};
  const dd::ShapeFrame* frame = nullptr;
};

/// Lets two bodies collide only through their proxies for each other.
class ProxyFilter final : public dc::CollisionFilter {
 public:
  ProxyFilter(const std::vector<Proxy>& proxies, const std::vector<BodyDef>& defs)
      : proxies_(proxies), defs_(defs) {}

  bool ignoresCollision(const dc::CollisionObject* a, const dc::CollisionObject* b) const override {
    const Proxy* pa = find(a->getShapeFrame());
    const Proxy* pb = find(b->getShapeFrame());
    if (pa == nullptr || pb == nullptr || pa->body == pb->body) return true;
    const BodyDef& da = defs_[pa->body];
    const BodyDef& db = defs_[pb->body];
    if (da.type == BodyType::fixed && db.type == BodyType::fixed) return true;
    const Surface s = surface_between(da, db);
    return !(pa->surface == s && pb->surface == s);
  }

  const Proxy* find(const dd::ShapeFrame* frame) const {
    for (const Proxy& p : proxies_) {
      if (p.frame == frame) return &p;
    }
    return nullptr;
  }

 private:
  const std::vector<Proxy>& proxies_;
  const std::vector<BodyDef>& defs_;
};

std::shared_ptr<dc::CollisionDetector> make_detector(Detector d) {
  switch (d) {
    case Detector::fcl:
    case Detector::fcl_mesh: {
      auto fcl = dc::FCLCollisionDetector::create();
      fcl->setPrimitiveShapeType(d == Detector::fcl ? dc::FCLCollisionDetector::PRIMITIVE
                                                    : dc::FCLCollisionDetector::MESH);
      return fcl;
    }
    case Detector::ode:
      return dc::OdeCollisionDetector::create();
    case Detector::dart:
      break;
  }
  return dc::DARTCollisionDetector::create();
}

std::unique_ptr<dart::constraint::BoxedLcpConstraintSolver> make_solver(Lcp lcp) {
  using namespace dart::constraint;
  auto dantzig = std::make_shared<DantzigBoxedLcpSolver>();
  auto pgs = std::make_shared<PgsBoxedLcpSolver>();
  switch (lcp) {
    case Lcp::dantzig:
      return std::make_unique<BoxedLcpConstraintSolver>(dantzig, nullptr);
    case Lcp::pgs:
      return std::make_unique<BoxedLcpConstraintSolver>(pgs, nullptr);
    case Lcp::dantzig_pgs:
      break;
  }
  return std::make_unique<BoxedLcpConstraintSolver>(dantzig, pgs);
}

/// One body as DART holds it.
struct DartBody {
  dd::SkeletonPtr skeleton;
  dd::BodyNode* node = nullptr;
};

/// A planar contact point of the last step (twins merged).
struct PlanarContact {
  ContactPoint point;
  std::size_t first = 0;  ///< index of its first DART contact
};

class DartWorld final : public World {
 public:
  explicit DartWorld(const DartSettings& settings)
      : settings_(settings), lease_(settings.constants) {}

  ~DartWorld() override {
    std::lock_guard<std::mutex> lock(structure_mutex());
    filter_.reset();
    world_.reset();
    bodies_.clear();
  }

  BodyId add_body(const BodyDef& def) override {
    if (world_) {
      throw InputError("dart: body '" + def.name +
                       "' added after the first apply_wrench or step, which built the world; "
                       "add every body first");
    }
    validate_body_def(def);
    defs_.push_back(def);
    wrenches_.emplace_back();
    return BodyId{static_cast<std::uint32_t>(defs_.size() - 1)};
  }

  void set_gravity(Vec2 gravity) override {
    gravity_ = gravity;
    if (world_) world_->setGravity(Eigen::Vector3d(gravity.x, gravity.y, 0.0));
  }

  void apply_wrench(BodyId id, const Wrench& w) override {
    check(id);
    if (defs_[id.index].type != BodyType::dynamic) return;  // fixed bodies ignore wrenches
    ensure_built();
    Wrench& acc = wrenches_[id.index];
    acc.fx += w.fx;
    acc.fy += w.fy;
    acc.torque += w.torque;
  }

  void step(double dt) override;

  Pose pose(BodyId id) const override {
    check(id);
    const BodyDef& def = defs_[id.index];
    if (!world_ || def.type != BodyType::dynamic) return def.pose;
    const dd::Skeleton& s = *bodies_[id.index].skeleton;
    return Pose{s.getPosition(0), s.getPosition(1), s.getPosition(2)};
  }

  Twist velocity(BodyId id) const override {
    check(id);
    const BodyDef& def = defs_[id.index];
    if (def.type != BodyType::dynamic) return Twist{};
    if (!world_) return def.velocity;
    const dd::Skeleton& s = *bodies_[id.index].skeleton;
    return Twist{s.getVelocity(0), s.getVelocity(1), s.getVelocity(2)};
  }

  ContactSummary contact_summary() const override {
    ContactSummary summary;
    for_each_contact([&summary](const ContactPoint& p, bool merged) {
      if (!merged) ++summary.count;
      summary.max_penetration = std::max(summary.max_penetration, p.penetration);
      summary.total_normal_impulse += p.normal_impulse;
    });
    return summary;
  }

  void contacts(std::vector<ContactPoint>& out) const override {
    out.clear();
    for_each_contact([&out](const ContactPoint& p, bool merged) {
      if (!merged) {
        out.push_back(p);
        return;
      }
      for (ContactPoint& same : out) {  // the earlier z copy of this point
        if (same.body_a == p.body_a && same.body_b == p.body_b &&
            std::abs(same.point.x - p.point.x) <= kTwinTolerance &&
            std::abs(same.point.y - p.point.y) <= kTwinTolerance) {
          same.normal_impulse += p.normal_impulse;
          same.penetration = std::max(same.penetration, p.penetration);
          return;
        }
      }
    });
  }

  void reset() override;

  const Capabilities& capabilities() const override { return kDartCapabilities; }
  std::size_t body_count() const override { return defs_.size(); }

 private:
  void check(BodyId id) const {
    if (id.index >= defs_.size()) throw RunError("dart: no body with this id");
  }

  void ensure_built() {
    if (world_) return;
    std::lock_guard<std::mutex> lock(structure_mutex());
    build();
  }

  void build();
  void add_skeleton(std::size_t i);
  void add_proxies(std::size_t i);
  void place(std::size_t i);
  bool state_is_finite() const;

  /// Calls f(point, merged) for every DART contact of the last step, in DART's order;
  /// merged is true when the point is the other z copy of an earlier point of the same
  /// pair of bodies.
  template <class F>
  void for_each_contact(F&& f) const;

  DartSettings settings_;
  ConstantsLease lease_;
  Vec2 gravity_{};
  std::vector<BodyDef> defs_;
  std::vector<Wrench> wrenches_;  // accumulated until the next step
  std::vector<DartBody> bodies_;
  std::vector<Proxy> proxies_;
  std::shared_ptr<ProxyFilter> filter_;
  std::shared_ptr<dart::simulation::World> world_;
  bool stepped_ = false;   // contacts exist (a step ran since the last reset)
  bool diverged_ = false;  // a step produced a non-finite state: until reset()
};

void DartWorld::build() {
  auto world = dart::simulation::World::create("peglab");
  world->setGravity(Eigen::Vector3d(gravity_.x, gravity_.y, 0.0));
  auto solver = make_solver(settings_.lcp);
  solver->setCollisionDetector(make_detector(settings_.detector));
  world->setConstraintSolver(std::move(solver));
  world_ = std::move(world);
  bodies_.clear();
  proxies_.clear();
  for (std::size_t i = 0; i < defs_.size(); ++i) add_skeleton(i);
  filter_ = std::make_shared<ProxyFilter>(proxies_, defs_);
  world_->getConstraintSolver()->getCollisionOption().collisionFilter = filter_;
  for (const DartBody& b : bodies_) world_->addSkeleton(b.skeleton);
  stepped_ = false;
  diverged_ = false;
}

/// Creates body i's skeleton, its proxies and its start state.
void DartWorld::add_skeleton(std::size_t i) {
  const BodyDef& def = defs_[i];
  DartBody b;
  b.skeleton = dd::Skeleton::create(std::to_string(i));
  if (def.type == BodyType::dynamic) {
    dd::PlanarJoint::Properties joint;
    joint.mName = "plane";
    joint.setXYPlane();
    b.node = b.skeleton->createJointAndBodyNodePair<dd::PlanarJoint>(nullptr, joint).second;
    const double inertia = box_inertia(def.shape, def.mass);
    b.node->setMass(def.mass);
    b.node->setMomentOfInertia(inertia, inertia, inertia);
  } else {
    auto pair = b.skeleton->createJointAndBodyNodePair<dd::WeldJoint>();
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(def.pose.x, def.pose.y, 0.0);
    t.linear() = Eigen::AngleAxisd(def.pose.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    pair.first->setTransformFromParentBodyNode(t);
    b.node = pair.second;
  }
  bodies_.push_back(std::move(b));
  add_proxies(i);
  place(i);
}

/// One collision shape on body i per distinct surface it meets.
void DartWorld::add_proxies(std::size_t i) {
  const BodyDef& def = defs_[i];
  std::vector<Surface> surfaces;
  for (std::size_t j = 0; j < defs_.size(); ++j) {
    if (j == i || (def.type == BodyType::fixed && defs_[j].type == BodyType::fixed)) continue;
    const Surface s = surface_between(def, defs_[j]);
    if (std::find(surfaces.begin(), surfaces.end(), s) == surfaces.end()) surfaces.push_back(s);
  }
  if (surfaces.empty()) surfaces.push_back(surface_between(def, def));  // meets nothing
  const BoxShape& s = def.shape;
  auto shape = std::make_shared<dd::BoxShape>(Eigen::Vector3d(
      2.0 * s.half_width, 2.0 * s.half_height, 2.0 * (s.half_width + s.half_height)));
  for (const Surface& surface : surfaces) {
    auto* node =
        bodies_[i].node->createShapeNodeWith<dd::CollisionAspect, dd::DynamicsAspect>(shape);
    dd::DynamicsAspect* dynamics = node->getDynamicsAspect();
    dynamics->setFrictionCoeff(surface.friction);                   // min(mu, mu) = mu
    dynamics->setRestitutionCoeff(std::sqrt(surface.restitution));  // product: restitution
    proxies_.push_back(Proxy{static_cast<std::uint32_t>(i), surface, node});
  }
}

/// Puts body i at its definition's pose and velocity, with nothing acting on it.
void DartWorld::place(std::size_t i) {
  const BodyDef& def = defs_[i];
  dd::Skeleton& s = *bodies_[i].skeleton;
  if (def.type == BodyType::dynamic) {
    const double q[3] = {def.pose.x, def.pose.y, def.pose.theta};
    const double v[3] = {def.velocity.vx, def.velocity.vy, def.velocity.omega};
    for (std::size_t k = 0; k < 3; ++k) {
      s.setPosition(k, q[k]);
      s.setVelocity(k, v[k]);
      s.setAcceleration(k, 0.0);
      s.setForce(k, 0.0);
    }
  }
  s.clearExternalForces();
  s.clearConstraintImpulses();
  wrenches_[i] = Wrench{};
}

void DartWorld::reset() {
  if (!world_) return;  // nothing has moved yet
  if (settings_.detector != Detector::dart) {
    // FCL and ODE keep broadphase state that orders the contacts: start afresh
    std::lock_guard<std::mutex> lock(structure_mutex());
    build();
    return;
  }
  for (std::size_t i = 0; i < defs_.size(); ++i) place(i);
  world_->reset();
  stepped_ = false;
  diverged_ = false;
}

void DartWorld::step(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw InputError("dart: step dt must be finite and > 0");
  ensure_built();
  if (diverged_) return;  // the state stays non-finite until reset()
  if (dt != world_->getTimeStep()) world_->setTimeStep(dt);
  for (std::size_t i = 0; i < defs_.size(); ++i) {
    if (defs_[i].type != BodyType::dynamic) continue;
    dd::Skeleton& s = *bodies_[i].skeleton;
    Wrench& w = wrenches_[i];
    s.setForce(0, w.fx);
    s.setForce(1, w.fy);
    s.setForce(2, w.torque);
    w = Wrench{};
  }
  world_->step(true);  // true: clears the forces just applied
  stepped_ = true;
  if (!state_is_finite()) diverged_ = true;
}

bool DartWorld::state_is_finite() const {
  for (std::size_t i = 0; i < defs_.size(); ++i) {
    if (defs_[i].type != BodyType::dynamic) continue;
    const dd::Skeleton& s = *bodies_[i].skeleton;
    for (std::size_t k = 0; k < 3; ++k) {
      if (!std::isfinite(s.getPosition(k)) || !std::isfinite(s.getVelocity(k))) return false;
    }
  }
  return true;
}

template <class F>
void DartWorld::for_each_contact(F&& f) const {
  if (!world_ || !stepped_) return;
  const std::vector<dc::Contact>& all = world_->getLastCollisionResult().getContacts();
  const double dt = world_->getTimeStep();
  for (std::size_t i = 0; i < all.size(); ++i) {
    const dc::Contact& c = all[i];
    const Proxy* a = filter_->find(c.collisionObject1->getShapeFrame());
    const Proxy* b = filter_->find(c.collisionObject2->getShapeFrame());
    if (a == nullptr || b == nullptr) continue;
    ContactPoint p;
    p.body_a = BodyId{a->body};
    p.body_b = BodyId{b->body};
    p.point = Vec2{c.point.x(), c.point.y()};
    p.normal = Vec2{-c.normal.x(), -c.normal.y()};  // DART's points from object 2 to object 1
    p.normal_impulse = c.force.dot(c.normal) * dt;
    p.penetration = std::max(0.0, c.penetrationDepth);
    bool merged = false;
    for (std::size_t j = 0; j < i && !merged; ++j) {
      const dc::Contact& o = all[j];
      merged = o.collisionObject1 == c.collisionObject1 &&
               o.collisionObject2 == c.collisionObject2 &&
               std::abs(o.point.x() - c.point.x()) <= kTwinTolerance &&
               std::abs(o.point.y() - c.point.y()) <= kTwinTolerance;
    }
    f(p, merged);
  }
}

}  // namespace

BackendEntry dart_backend() {
  BackendEntry e;
  e.name = "dart";
  e.description = "DART 6.12: double, boxed LCP (Dantzig), planar joints, box-box contacts";
  const DartSettings d;
  e.settings = {
      integer_param("collision_detector", static_cast<int>(d.detector), 0, 3,
                    "0 DART's own (brute force, dBoxBox-like box-box), 1 FCL with analytic "
                    "primitives, 2 FCL with boxes as meshes (DART's default), 3 ODE's"),
      integer_param("lcp_solver", static_cast<int>(d.lcp), 0, 2,
                    "0 Dantzig with PGS when it fails (DART's default; Dantzig fails on 8% of "
                    "the peg's contact steps), 1 Dantzig alone (failed steps lose their "
                    "impulses), 2 PGS alone"),
      real_param("erp", d.constants.erp, 0.0, 1.0,
                 "fraction of a contact's penetration removed per step [1] (DART's 0.01); "
                 "process-wide"),
      real_param("max_error_reduction_velocity", d.constants.max_erv, 0.0, 1e6,
                 "cap [m/s] on the separating velocity of the push-out (DART's 1e-3); "
                 "process-wide"),
      real_param("cfm", d.constants.cfm, 1e-9, 1.0,
                 "constraint force mixing, relative to each row's diagonal (DART's 1e-5); "
                 "process-wide"),
      real_param("error_allowance", d.constants.error_allowance, 0.0, 1.0,
                 "penetration [m] left uncorrected (DART's 0); process-wide"),
  };
  e.make = [](const ParamSet& values) -> std::unique_ptr<World> {
    DartSettings s;
    s.detector = static_cast<Detector>(values.integer("collision_detector"));
    s.lcp = static_cast<Lcp>(values.integer("lcp_solver"));
    s.constants.erp = values.real("erp");
    s.constants.max_erv = values.real("max_error_reduction_velocity");
    s.constants.cfm = values.real("cfm");
    s.constants.error_allowance = values.real("error_allowance");
    return std::make_unique<DartWorld>(s);
  };
  return e;
}

}  // namespace peglab
