// Bullet 3.24 adapter, double precision (the -float64 libraries, BT_USE_DOUBLE_PRECISION).
//
// Bullet is a 3-D engine; the adapter makes it planar and gives it peglab's semantics:
// - Planar. Each dynamic body has setLinearFactor(1, 1, 0) and setAngularFactor(0, 0, 1),
//   so impulses, forces and torques are masked to x, y and rotation about z; z and the
//   tilt stay exactly 0. Every body is a btBoxShape(hw, hh, hz) centred on z = 0 with
//   hz = hw + hh (see z_half_thickness). Bullet's implicit gyroscopic term, on by default,
//   is switched off: it is zero for rotation about a principal axis and only adds rounding.
// - Mass and inertia are given: mass from BodyDef, inertia (I, I, I) with I =
//   box_inertia(shape, mass) about z; the x and y entries are irrelevant (those rotations
//   are locked) and are set equal so that the inertia tensor is rotation invariant.
// - Friction. Bullet combines two bodies' friction as the product f1 f2 (clamped to 10);
//   peglab's rule is sqrt(f1 f2). Each body is given friction sqrt(f_i), so Bullet's
//   product is sqrt(f1) sqrt(f2) = sqrt(f1 f2), exact up to one rounding. A combined
//   friction above 10 is still clamped to 10 by Bullet.
// - Restitution. Bullet multiplies restitutions too; each body is given sqrt(r_i), so a
//   contact gets the geometric mean sqrt(r1 r2) (0 when either is 0, as in every peglab
//   task). Bullet applies no restitution below a relative normal speed of 0.2 m/s.
// - Stepping. step(dt) is stepSimulation(dt, 0): Bullet's variable-step path, exactly one
//   internal step of dt, never the default 1/60 s fixed step with interpolation. The
//   integrator is semi-implicit Euler: after n steps under a constant force,
//   v = F n dt / m and x = F dt^2 n (n + 1) / (2 m), to rounding. Bullet clamps one step's
//   rotation to pi/4 rad (|omega| dt <= pi/4), which keeps the angle unwrapping exact.
// - Forces. apply_wrench is applyCentralForce + applyTorque; stepSimulation clears every
//   dynamic body's force and torque at its end, so a wrench holds for exactly one step.
//   A wrench on a fixed body is ignored, as in Box2D.
// - Angle. The heading is read from the body's rotation matrix as atan2(R10, R00) (the
//   matrix is what btTransform stores, so no quaternion round trip) and unwrapped after
//   each step by counting whole turns: theta = theta0 + (wrapped - wrapped0) + 2 pi turns.
//   It starts exactly at the definition's theta and does not drift with the step count.
// - Sleeping is disabled (DISABLE_DEACTIVATION on every body).
// - reset() destroys and rebuilds the dispatcher, broadphase, solver, world and bodies
//   (re-added in the original order) from the stored definitions: an in-place reset keeps
//   persistent manifolds, cached impulses and broadphase state, and is then not
//   bit-identical to the first run. Only the collision configuration is kept (see
//   BulletWorld::configuration_).
// - Solver. Contacts are solved by projected Gauss-Seidel. Two defaults differ from
//   Bullet's, both measured on a 1 kg box hitting a wall head-on at 2 m/s with friction
//   0.3: (1) warm starting is off: Bullet skips (rather than clamps) a point's friction row
//   once its normal impulse reaches 0, so friction from a warm-started impulse that the
//   iterations then remove survives, and the box rebounds at 5 mm/s spinning at 0.01 rad/s
//   for any iteration count; without it the rebound is 4e-4 m/s at 10 iterations and
//   1e-6 m/s at 20, hence (2) 20 iterations instead of 10; (3) split impulse is used for
//   every penetration (threshold 0, Bullet's 0.04 m), so that pushing out of an overlap
//   adds no velocity (Baumgarte would act as a restitution of about erp); (4) split impulse's
//   turn ERP is 1, not Bullet's 0.1, which applies only a tenth of the rotational push-out
//   (a peg wedged at the slot mouth was then turned out of an overlap ten times slower
//   than it was moved out: at 4 substeps it slid into the slot where the others jam).
// - Contacts come from the dispatcher's persistent manifolds. Box-box collision (an exact
//   separating-axis test, no rounded margin) only creates overlapping points; a point the
//   manifold keeps after it separated or slid (within its breaking threshold) still acts as
//   a speculative contact at the place it was made. The threshold is 1e-4 m per manifold
//   (Dispatcher below; Bullet's is a process-wide 0.02, scaled by shape size unless the
//   relative flag is cleared): with 0.02 the points a sliding wedge leaves behind push
//   from where the contact was, the peg's PD jam converges at order 0.5 to a pose 0.1 m/rad
//   from Box2D's and MuJoCo's (which agree to 0.006), and on the seed problem (seed 1) PI2
//   needs 272 iterations and FD 35, where they need 174 and 24 on Box2D; with 1e-4 the jam
//   converges at first order to theirs and they need 148 and 21 (docs/physics-step.md).
//   0 is too small: a resting face contact whose corner opens by 1e-7 m loses that point
//   each step, and friction fails.
//   A point counts as touching when it overlapped at the last collision test or carried
//   normal impulse in the last solve (a resting face contact leaves one corner ~1e-7 m
//   apart yet loaded). Because the boxes are prisms, each planar contact point comes twice,
//   at z = -hz and z = +hz; the copies are merged into one planar point with their
//   impulses summed, so a face contact gives 2 points as in Box2D. Penetration is measured
//   from the current poses, like Box2D's separations. A new contact is only found once the
//   boxes overlap, so a body arriving at normal speed v first sinks in by up to v dt; the
//   overlap is then removed at erp per step.
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "peglab/backends/bullet.hpp"
#include "peglab/core/errors.hpp"

namespace peglab {
namespace {

static_assert(sizeof(btScalar) == sizeof(double), "the adapter needs Bullet's double build");

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Two manifold points closer than this in the plane [m] are one planar contact point.
constexpr double kPlanarMergeDistance = 1e-7;

// Manifolds and collision algorithms preallocated per world (Bullet's default, 4096 of
// each, takes about 7 MB and 0.3 ms to set up). Beyond this many touching pairs Bullet
// falls back to the heap, which is correct, only slower.
constexpr int kPoolSize = 256;

const Capabilities kBulletCapabilities{
    .reports_penetration = true,
    .exact_reset = true,
    .double_precision = true,
    .contact_skin = 0.0,
    .position_tolerance = 1e-3,
    .contact_model = "sequential impulses (PGS), double, exact box-box SAT contacts, no skin",
};

struct BulletSettings {
  int solver_iterations = 20;
  double erp = 0.2;
  bool split_impulse = true;
  double split_impulse_threshold = 0.0;
  double split_impulse_turn_erp = 1.0;  // Bullet's 0.1 applies a tenth of the turn
  // chosen by the refinement study (Bullet's gContactBreakingThreshold is 0.02): see the top
  double contact_breaking_threshold = 1e-4;
  double warm_starting = 0.0;
};

/// Gives every new persistent manifold the world's own breaking threshold: Bullet's is a
/// process-wide global (gContactBreakingThreshold), which worlds with different settings
/// on several threads must not share.
class Dispatcher final : public btCollisionDispatcher {
 public:
  Dispatcher(btCollisionConfiguration* configuration, double breaking_threshold)
      : btCollisionDispatcher(configuration), breaking_threshold_(breaking_threshold) {}
  btPersistentManifold* getNewManifold(const btCollisionObject* a,
                                       const btCollisionObject* b) override {
    btPersistentManifold* m = btCollisionDispatcher::getNewManifold(a, b);
    m->setContactBreakingThreshold(breaking_threshold_);
    return m;
  }

 private:
  double breaking_threshold_;
};

/// Half thickness [m] of a body's prism along z. It must exceed any in-plane overlap two
/// boxes can reach, or Bullet's separating-axis test would pick a z face as the contact
/// normal (whose impulse the planar constraint then discards): hw + hh is at least the
/// box's projected half extent on any in-plane axis, so the z overlap of two such prisms
/// is always the larger one. The value affects nothing else (mass and inertia are given).
double z_half_thickness(const BoxShape& shape) { return shape.half_width + shape.half_height; }

double wrapped_angle(const btTransform& t) {
  const btMatrix3x3& r = t.getBasis();
  return std::atan2(r[1][0], r[0][0]);
}

/// Bullet's whole simulation state, rebuilt by reset(). Members are destroyed in reverse
/// order: the world first (it removes the bodies and returns every manifold and collision
/// algorithm to the configuration's pools), then the bodies, the solver, the broadphase
/// and the dispatcher.
struct Engine {
  Engine(btDefaultCollisionConfiguration& configuration, const BulletSettings& s) {
    dispatcher = std::make_unique<Dispatcher>(&configuration, s.contact_breaking_threshold);
    // the breaking threshold as set, rather than scaled by each shape's bounding radius,
    // which the z thickness would inflate
    dispatcher->setDispatcherFlags(
        dispatcher->getDispatcherFlags() &
        ~btCollisionDispatcher::CD_USE_RELATIVE_CONTACT_BREAKING_THRESHOLD);
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<btSequentialImpulseConstraintSolver>();
    world = std::make_unique<btDiscreteDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                      solver.get(), &configuration);
    btContactSolverInfo& info = world->getSolverInfo();
    info.m_numIterations = s.solver_iterations;
    info.m_erp = s.erp;   // non-contact constraints (none today), kept consistent
    info.m_erp2 = s.erp;  // contacts
    info.m_splitImpulse = s.split_impulse ? 1 : 0;
    info.m_splitImpulsePenetrationThreshold = -s.split_impulse_threshold;
    // the share of split impulse's rotational push-out applied (its linear part is whole)
    info.m_splitImpulseTurnErp = s.split_impulse_turn_erp;
    info.m_warmstartingFactor = s.warm_starting;
  }

  std::unique_ptr<Dispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
};

/// Unwrapping state of one body's heading.
struct Heading {
  double theta0 = 0.0;    ///< the definition's theta [rad]
  double wrapped0 = 0.0;  ///< Bullet's wrapped angle at creation [rad]
  double wrapped = 0.0;   ///< Bullet's wrapped angle after the last step [rad]
  double turns = 0.0;     ///< whole turns crossed since creation
  double theta = 0.0;     ///< unwrapped heading [rad]
};

/// One planar contact point as read from a manifold point.
struct PlanarPoint {
  Vec2 point{};
  Vec2 normal{};
  double impulse = 0.0;
  double penetration = 0.0;
};

class BulletWorld final : public World {
 public:
  explicit BulletWorld(const BulletSettings& settings) : settings_(settings) {
    btDefaultCollisionConstructionInfo pools;
    pools.m_defaultMaxPersistentManifoldPoolSize = kPoolSize;
    pools.m_defaultMaxCollisionAlgorithmPoolSize = kPoolSize;
    configuration_ = std::make_unique<btDefaultCollisionConfiguration>(pools);
    rebuild();
  }

  BodyId add_body(const BodyDef& def) override {
    validate_body_def(def);
    const BoxShape& s = def.shape;
    auto shape =
        std::make_unique<btBoxShape>(btVector3(s.half_width, s.half_height, z_half_thickness(s)));
    defs_.push_back(def);
    shapes_.push_back(std::move(shape));
    headings_.emplace_back();
    create(defs_.size() - 1);
    return BodyId{static_cast<std::uint32_t>(defs_.size() - 1)};
  }

  void set_gravity(Vec2 gravity) override {
    gravity_ = gravity;
    engine_->world->setGravity(btVector3(gravity.x, gravity.y, 0.0));
  }

  void apply_wrench(BodyId id, const Wrench& w) override {
    btRigidBody& body = at(id);
    if (defs_[id.index].type == BodyType::fixed) return;  // as Box2D: no effect on fixed bodies
    body.applyCentralForce(btVector3(w.fx, w.fy, 0.0));
    body.applyTorque(btVector3(0.0, 0.0, w.torque));
  }

  void step(double dt) override {
    // Bullet silently skips a step shorter than its epsilon.
    if (!(dt > SIMD_EPSILON) || !std::isfinite(dt)) {
      throw InputError("bullet: step(dt) needs a finite dt > 2.2e-16 s");
    }
    engine_->world->stepSimulation(dt, 0);
    for (std::size_t i = 0; i < headings_.size(); ++i) {
      if (defs_[i].type == BodyType::dynamic) update_heading(i);
    }
  }

  Pose pose(BodyId id) const override {
    const btVector3& p = at(id).getWorldTransform().getOrigin();
    return Pose{p.x(), p.y(), headings_[id.index].theta};
  }

  Twist velocity(BodyId id) const override {
    const btRigidBody& body = at(id);
    const btVector3& v = body.getLinearVelocity();
    return Twist{v.x(), v.y(), body.getAngularVelocity().z()};
  }

  ContactSummary contact_summary() const override {
    ContactSummary summary;
    for_each_contact([&summary](BodyId, BodyId, const PlanarPoint& p, int, bool merged) {
      if (!merged) ++summary.count;
      summary.max_penetration = std::max(summary.max_penetration, p.penetration);
      summary.total_normal_impulse += p.impulse;
    });
    return summary;
  }

  void contacts(std::vector<ContactPoint>& out) const override {
    out.clear();
    std::size_t first = 0;  // index in out of the current manifold's first planar point
    for_each_contact(
        [&out, &first](BodyId a, BodyId b, const PlanarPoint& p, int planar, bool merged) {
          if (merged) {
            // the other z copy of a planar point already reported
            ContactPoint& same = out[first + static_cast<std::size_t>(planar)];
            same.normal_impulse += p.impulse;
            same.penetration = std::max(same.penetration, p.penetration);
            return;
          }
          if (planar == 0) first = out.size();
          ContactPoint c;
          c.body_a = a;
          c.body_b = b;
          c.point = p.point;
          c.normal = p.normal;
          c.normal_impulse = p.impulse;
          c.penetration = p.penetration;
          out.push_back(c);
        });
  }

  void reset() override { rebuild(); }

  const Capabilities& capabilities() const override { return kBulletCapabilities; }
  std::size_t body_count() const override { return defs_.size(); }

 private:
  /// Creates body i from its definition and adds it to the current world.
  void create(std::size_t i) {
    const BodyDef& def = defs_[i];
    const bool dynamic = def.type == BodyType::dynamic;
    const double mass = dynamic ? def.mass : 0.0;
    const double inertia = dynamic ? box_inertia(def.shape, def.mass) : 0.0;

    btTransform start;
    start.setIdentity();
    start.setOrigin(btVector3(def.pose.x, def.pose.y, 0.0));
    start.setRotation(btQuaternion(btVector3(0.0, 0.0, 1.0), def.pose.theta));

    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shapes_[i].get(),
                                                  btVector3(inertia, inertia, inertia));
    info.m_startWorldTransform = start;
    info.m_friction = std::sqrt(def.friction);        // Bullet's product -> sqrt(f1 f2)
    info.m_restitution = std::sqrt(def.restitution);  // Bullet's product -> sqrt(r1 r2)
    info.m_linearDamping = 0.0;
    info.m_angularDamping = 0.0;
    auto body = std::make_unique<btRigidBody>(info);
    body->setUserIndex(static_cast<int>(i));
    body->setActivationState(DISABLE_DEACTIVATION);
    if (dynamic) {
      body->setLinearFactor(btVector3(1.0, 1.0, 0.0));
      body->setAngularFactor(btVector3(0.0, 0.0, 1.0));
      body->setFlags(body->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
      body->setLinearVelocity(btVector3(def.velocity.vx, def.velocity.vy, 0.0));
      body->setAngularVelocity(btVector3(0.0, 0.0, def.velocity.omega));
    }
    engine_->world->addRigidBody(body.get());

    Heading& h = headings_[i];
    h.theta0 = def.pose.theta;
    h.wrapped0 = wrapped_angle(body->getWorldTransform());
    h.wrapped = h.wrapped0;
    h.turns = 0.0;
    h.theta = h.theta0;
    engine_->bodies.push_back(std::move(body));
  }

  void update_heading(std::size_t i) {
    Heading& h = headings_[i];
    const double w = wrapped_angle(engine_->bodies[i]->getWorldTransform());
    // a step turns by at most pi/4 (Bullet's clamp), so a jump above pi is a wrap
    const double jump = w - h.wrapped;
    if (jump > std::numbers::pi) {
      h.turns -= 1.0;
    } else if (jump < -std::numbers::pi) {
      h.turns += 1.0;
    }
    h.wrapped = w;
    h.theta = h.theta0 + (w - h.wrapped0) + kTwoPi * h.turns;
  }

  void rebuild() {
    engine_.reset();  // the old world goes before the new one is made
    engine_ = std::make_unique<Engine>(*configuration_, settings_);
    engine_->world->setGravity(btVector3(gravity_.x, gravity_.y, 0.0));
    engine_->bodies.reserve(defs_.size());
    for (std::size_t i = 0; i < defs_.size(); ++i) create(i);
  }

  /// Calls f(body_a, body_b, point, planar, merged) for every touching manifold point:
  /// planar numbers the distinct planar points of one manifold from 0 in the order they
  /// are first met; merged is true when the point is the other z copy of planar point
  /// `planar`, already reported.
  template <class F>
  void for_each_contact(F&& f) const {
    btCollisionDispatcher& dispatcher = *engine_->dispatcher;
    const int manifolds = dispatcher.getNumManifolds();
    for (int m = 0; m < manifolds; ++m) {
      const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
      const btCollisionObject* a = manifold->getBody0();
      const btCollisionObject* b = manifold->getBody1();
      const btTransform& ta = a->getWorldTransform();
      const btTransform& tb = b->getWorldTransform();
      const BodyId id_a{static_cast<std::uint32_t>(a->getUserIndex())};
      const BodyId id_b{static_cast<std::uint32_t>(b->getUserIndex())};
      // planar points already reported for this manifold (at most 4 points in a manifold)
      std::array<Vec2, MANIFOLD_CACHE_SIZE> seen{};
      int seen_count = 0;
      const int points = manifold->getNumContacts();
      for (int j = 0; j < points; ++j) {
        const btManifoldPoint& cp = manifold->getContactPoint(j);
        // touching: overlapping at the last collision test, or pushed by the last solve
        if (cp.getDistance() > 0.0 && !(cp.getAppliedImpulse() > 0.0)) continue;
        const btVector3 on_a = ta * cp.m_localPointA;
        const btVector3 on_b = tb * cp.m_localPointB;
        const btVector3& n = cp.m_normalWorldOnB;  // points from B to A
        PlanarPoint p;
        p.point = Vec2{0.5 * (on_a.x() + on_b.x()), 0.5 * (on_a.y() + on_b.y())};
        p.normal = Vec2{-n.x(), -n.y()};
        p.impulse = cp.getAppliedImpulse();
        p.penetration = std::max(0.0, -(on_a - on_b).dot(n));
        int planar = 0;
        while (planar < seen_count &&
               !(std::abs(seen[planar].x - p.point.x) <= kPlanarMergeDistance &&
                 std::abs(seen[planar].y - p.point.y) <= kPlanarMergeDistance)) {
          ++planar;
        }
        const bool merged = planar < seen_count;
        if (!merged) seen[seen_count++] = p.point;
        f(id_a, id_b, p, planar, merged);
      }
    }
  }

  btRigidBody& at(BodyId id) const {
    if (id.index >= engine_->bodies.size()) throw RunError("bullet: no body with this id");
    return *engine_->bodies[id.index];
  }

  BulletSettings settings_;
  Vec2 gravity_{};
  std::vector<BodyDef> defs_;
  std::vector<std::unique_ptr<btBoxShape>> shapes_;  // outlive every engine
  std::vector<Heading> headings_;
  // The collision configuration holds no simulation state (the collision create functions
  // and two memory pools, all of whose blocks the old world returned), so it is kept
  // across resets: it is half of a reset's cost. Only the addresses of manifolds differ
  // between runs, and nothing in Bullet orders by address.
  std::unique_ptr<btDefaultCollisionConfiguration> configuration_;
  std::unique_ptr<Engine> engine_;
};

}  // namespace

BackendEntry bullet_backend() {
  BackendEntry e;
  e.name = "bullet";
  e.description = "Bullet 3.24: double, sequential impulses, bodies constrained to the plane";
  const BulletSettings d;
  e.settings = {
      integer_param("solver_iterations", d.solver_iterations, 1, 1000,
                    "contact solver iterations per step [1] (Bullet's 10 leaves 4e-4 m/s "
                    "rebound after a 2 m/s impact, 20 leaves 1e-6)"),
      real_param("erp", d.erp, 0.0, 1.0,
                 "fraction of a contact's penetration removed per step [1] (Bullet's 0.2)"),
      bool_param("split_impulse", d.split_impulse,
                 "remove penetration with a position-only impulse that adds no velocity "
                 "(else Baumgarte, which pushes bodies apart with speed) [bool]"),
      real_param("split_impulse_threshold", d.split_impulse_threshold, 0.0, 1.0,
                 "penetration [m] beyond which split impulse is used, Baumgarte below "
                 "(Bullet's 0.04; 0: always split)"),
      real_param("split_impulse_turn_erp", d.split_impulse_turn_erp, 0.0, 1.0,
                 "share of split impulse's rotational push-out applied per step [1] (Bullet's "
                 "0.1 turns a body out of an overlap ten times slower than it moves it out)"),
      real_param("contact_breaking_threshold", d.contact_breaking_threshold, 0.0, 1.0,
                 "a manifold point is dropped once its bodies separate (or slide) this far [m]; "
                 "until then it acts as a speculative contact whose lever arm lags the true "
                 "contact (Bullet's 0.02 moves the peg's PD jam 0.1 from Box2D's and MuJoCo's at "
                 "every step; 0 drops resting contacts that open by 1e-7 m)"),
      real_param("warm_starting", d.warm_starting, 0.0, 1.0,
                 "fraction of last step's contact impulse the solver starts from [1] "
                 "(Bullet's 0.85 leaves spurious friction after impacts)"),
  };
  e.make = [](const ParamSet& values) -> std::unique_ptr<World> {
    BulletSettings s;
    s.solver_iterations = values.integer("solver_iterations");
    s.erp = values.real("erp");
    s.split_impulse = values.boolean("split_impulse");
    s.split_impulse_threshold = values.real("split_impulse_threshold");
    s.split_impulse_turn_erp = values.real("split_impulse_turn_erp");
    s.contact_breaking_threshold = values.real("contact_breaking_threshold");
    s.warm_starting = values.real("warm_starting");
    return std::make_unique<BulletWorld>(s);
  };
  return e;
}

}  // namespace peglab
