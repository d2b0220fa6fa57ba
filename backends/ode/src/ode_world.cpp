// ODE 0.16.2 adapter, double precision (Debian's libode is built with dDOUBLE: ode.pc says so,
// and a static_assert below checks dReal).
//
// ODE is a 3-D engine; the adapter makes it planar and gives it peglab's semantics:
// - Planar. Each dynamic body is a box prism of z half-thickness hw + hh (as in the Bullet
//   adapter: larger than any in-plane overlap, so dBoxBox never takes a z face as the
//   contact normal) held in the plane z = 0 by a Plane2D joint (constraint rows vz = 0,
//   wx = 0, wy = 0 inside the solve). Plane2D corrects z drift by ERP but not the
//   orientation: its angular correction is left to the application (ODE's demo_plane2d
//   re-projects the orientation every step), so after every step the adapter re-projects
//   each body (drift_correction, on by default): the quaternion is made a pure rotation
//   about z, wx = wy = 0, z = 0, vz = 0. Without it the constraint's CFM lets the rows
//   drift at rounding level and nothing restores them.
// - Mass and inertia are given: mass from BodyDef and inertia diag(I, I, I) with I =
//   box_inertia(shape, mass) (the x and y entries act on no free motion). The gyroscopic
//   term is off (zero for rotation about a principal axis, it only adds rounding).
// - Integration. dWorldStep is semi-implicit Euler: velocities from forces and constraint
//   impulses first, then positions from the new velocities. Rotation uses ODE's finite
//   rotation mode, so one step turns a body by exactly omega dt (ODE's default
//   infinitesimal update normalises q + dt/2 w q, which turns it by 2 atan(omega dt / 2):
//   5e-4 rad short after 100 steps of 0.02 s at 2 rad/s).
// - Angle. theta is read from the re-projected quaternion as 2 atan2(q3, q0) and unwrapped by
//   counting whole turns from the definition's theta (as the Bullet adapter does).
// - Forces. apply_wrench is dBodyAddForce + dBodyAddTorque; ODE zeroes the accumulators
//   after every step, so a wrench holds for exactly one step. Ignored on a fixed body.
// - Gravity is zero unless set; auto-disable (ODE's sleeping) is off on the world and on
//   every body; no damping.
// - Collision. No ODE space: the adapter calls dCollide itself for every dynamic-vs-other
//   pair, in the order the bodies were added (deterministic, and no broadphase state that
//   a reset would have to restore). Box-box is dBoxBox. For two prisms it returns each planar
//   contact point twice, at +z and -z (a face contact: 4 points, 2 planar); the adapter
//   merges the twins into one point at z = 0, so the solver sees each planar point once and
//   no contact pushes on the locked rotations. contacts_per_pair (dCollide's limit, default
//   4) must keep both twins: measured, a face contact gives 4 points with the limit >= 4;
//   with 3 one planar point loses its twin (harmless after the merge), with 2 dBoxBox keeps
//   the two planar points, with 1 only one of them.
// - Contacts are found at the start of each step from the poses then (as Box2D and MuJoCo
//   do), a contact joint per planar point, all emptied before the next step; contacts() and
//   contact_summary() report those of the last step: the point, the normal from body_a to
//   body_b (ODE's points from geom 2 to geom 1), the depth as dBoxBox found it, and the
//   normal impulse from the joint's feedback force times dt. None before the first step or
//   after reset(). A contact is found only once the boxes overlap, so a body arriving at
//   normal speed v first sinks in by up to v dt.
// - Friction. mu = combined_friction(f1, f2) = sqrt(f1 f2) (ODE has no rule of its own: the
//   contact's surface carries it). With coulomb_friction (default) the mode is
//   dContactApprox1: the friction limit is mu times the normal force of the same solve
//   (ODE's default, dContactApprox0, makes mu a constant force limit in newtons). The first
//   friction direction is set (dContactFDir1) to the in-plane tangent and the second, along
//   z, is switched off (dContactMu2 with mu2 = 0): so ODE's friction pyramid is exact
//   Coulomb friction in the plane. A zero mu gives a frictionless contact.
// - Restitution. dContactBounce with the geometric mean sqrt(r1 r2) (Bullet's rule; ODE has
//   none), above bounce_velocity of approach; 0 when either is 0.
// - Penetration. ODE removes overlap Baumgarte-style: the normal row asks for a separating
//   velocity erp depth / dt, which survives the step as velocity (a restitution of sorts).
//   max_correcting_vel caps it (ODE's default: unbounded); see its default below.
// - Solver. dWorldStep (default): ODE's Dantzig LCP, exact up to rounding, no random numbers
//   and no warm starting, so a run depends only on its inputs. quickstep selects
//   dWorldQuickStep (projected Gauss-Seidel, quickstep_iterations sweeps): it reorders its
//   rows every 8 sweeps with dRandInt from ODE's one process-wide seed, so its results
//   depend on every other QuickStep call in the process (and, on several threads, on their
//   scheduling). The adapter gives each world its own seed: it is installed, the step run and
//   the seed read back under one process-wide mutex, and reset() rewinds it. QuickStep
//   worlds are then deterministic and reset exactly, but their steps never run in parallel.
// - Threads. dInitODE2 is called once per process; every thread that steps a world calls
//   dAllocateODEDataForThread first (and cleans up at its exit). A world steps through
//   ODE's default threading implementation unless told otherwise, and that default is one
//   process-wide object with no locking: two worlds stepping on two threads corrupt it
//   (measured: `peglab learn --jobs 2` fails with ODE's "assertion false in WaitWakeup()
//   [threading_fake_sync.h]" or crashes). Each world therefore gets its own self-threaded
//   implementation (dThreadingAllocateSelfThreadedImplementation); the step itself still
//   runs on the calling thread. ODE's error and debug
//   handlers (process-wide; the defaults print and abort) are replaced, once, by ones that
//   throw RunError, and its message handler by a silent one; a world an error interrupted
//   is rebuilt by reset().
// - reset() sets every body back to its definition (pose, velocity, cleared accumulators),
//   empties the contacts and rewinds the unwrapped angle and the QuickStep seed: ODE keeps no
//   other state between steps (dWorldStep caches only memory), so the replay is
//   bit-identical, as a fresh world is (tests/backends).
// - Divergence. After each step a non-finite pose or velocity stops the world: it is not
//   stepped again until reset(), and its NaN state is what the rollout sees and flags.
#include <ode/ode.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <mutex>
#include <numbers>
#include <string>
#include <vector>

#include "peglab/backends/ode.hpp"
#include "peglab/core/errors.hpp"

namespace peglab {
namespace {

static_assert(sizeof(dReal) == sizeof(double), "the adapter needs ODE's double build");

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Two dBoxBox points closer than this in the plane [m] are one planar contact point.
constexpr double kPlanarMergeDistance = 1e-7;
// The most points dCollide may return for one pair (the buffer's size).
constexpr int kMaxContactsPerPair = 16;

const Capabilities kOdeCapabilities{
    .reports_penetration = true,
    .exact_reset = true,
    .double_precision = true,
    .contact_skin = 0.0,
    .position_tolerance = 1e-3,
    .contact_model =
        "Dantzig LCP (dWorldStep), double, dBoxBox contacts, Coulomb friction "
        "(dContactApprox1), Baumgarte push-out capped by max_correcting_vel",
};

// The defaults, measured on the PD peg at the default step (32 substeps; it jams at the slot
// mouth) and on a 1 kg box hitting a wall at 2 m/s (tests/backends/settings_test.cpp):
// - max_correcting_vel 0.1 m/s: uncapped, the push-out of the impact's overlap rebounds the
//   box at 0.15, 0.29 and 0.34 m/s at dt 10, 5 and 0.625 ms (7-17% of the impact speed; Box2D
//   and Bullet 0, MuJoCo 0.19-0.30); capped, at the cap. The peg's PD jam, the edge case
//   (0.1151, -0.1921) and the points (0.3, -0.06) and (-0.8, -1.6) end the same to 4 digits
//   at 32 and 256 substeps with 1e6, 0.1, 0.01 or 0.001; resting contacts stay within 1e-11 m.
//   0.1 bounds the bounce at 5% of a 2 m/s impact and still removes a 4 mm overlap (the
//   deepest at the default step) within 0.04 s.
// - dWorldStep: QuickStep (20 sweeps) ends the jam 0.0015 m/rad from it and not at rest
//   (4e-6 m/s); dWorldStep's jam is within 0.001 of MuJoCo's and 0.0034 of Box2D's final pose.
// - coulomb_friction: with ODE's constant limit the jam ends 0.15 off (a 0.3 N limit on a
//   1/16 kg peg).
// - drift_correction: without it the jam's final state changes by 1e-14 (the tilt stays at
//   rounding level on this scene); kept on because nothing else bounds that drift.
struct OdeSettings {
  bool quickstep = false;
  int quickstep_iterations = 20;  // ODE's default
  double erp = 0.2;               // ODE's default
  double cfm = 1e-10;             // ODE's default in double precision
  double max_correcting_vel = 0.1;
  double surface_layer = 0.0;
  int contacts_per_pair = 4;
  bool coulomb_friction = true;
  bool drift_correction = true;
  double bounce_velocity = 0.01;
};

// ---- process-wide ODE state ----------------------------------------------------------------

[[noreturn]] void throw_ode_error(int errnum, const char* message, va_list ap) {
  char text[512];
  std::vsnprintf(text, sizeof text, message, ap);
  throw RunError("ode: error " + std::to_string(errnum) + ": " + text);
}

void ignore_ode_message(int, const char*, va_list) {}

/// ODE's per-thread data, allocated on a thread's first use and released at its exit.
struct OdeThreadData {
  OdeThreadData() {
    if (dAllocateODEDataForThread(dAllocateMaskAll) == 0) {
      throw RunError("ode: dAllocateODEDataForThread failed");
    }
  }
  ~OdeThreadData() { dCleanupODEAllDataForThread(); }
  OdeThreadData(const OdeThreadData&) = delete;
  OdeThreadData& operator=(const OdeThreadData&) = delete;
};

/// Initialises ODE once per process and this thread's data once per thread (called on every
/// step, so the common case is one thread-local flag).
void ensure_ode() {
  thread_local bool ready = false;
  if (ready) return;
  static std::once_flag once;
  std::call_once(once, [] {
    if (dInitODE2(0) == 0) throw RunError("ode: dInitODE2 failed");
    dSetErrorHandler(throw_ode_error);
    dSetDebugHandler(throw_ode_error);
    dSetMessageHandler(ignore_ode_message);
  });
  thread_local OdeThreadData data;
  ready = true;
}

/// Serialises QuickStep calls, which read and advance ODE's one random seed.
std::mutex& quickstep_mutex() {
  static std::mutex mutex;
  return mutex;
}

// ---- owned ODE objects ------------------------------------------------------------------------

struct WorldDeleter {
  void operator()(dxWorld* w) const { dWorldDestroy(w); }
};
struct GroupDeleter {
  void operator()(dxJointGroup* g) const { dJointGroupDestroy(g); }
};
struct GeomDeleter {
  void operator()(dxGeom* g) const { dGeomDestroy(g); }
};
struct ThreadingDeleter {
  void operator()(dxThreadingImplementation* t) const { dThreadingFreeImplementation(t); }
};

double z_half_thickness(const BoxShape& shape) { return shape.half_width + shape.half_height; }

void quaternion_about_z(double theta, dQuaternion q) {
  q[0] = std::cos(0.5 * theta);
  q[1] = 0.0;
  q[2] = 0.0;
  q[3] = std::sin(0.5 * theta);
}

/// The heading of a body (wrapped to (-pi, pi]) from a quaternion about z.
double wrapped_angle(const dReal* q) {
  double a = 2.0 * std::atan2(q[3], q[0]);
  if (a > std::numbers::pi) a -= kTwoPi;
  if (a <= -std::numbers::pi) a += kTwoPi;
  return a;
}

/// Unwrapping state of one body's heading.
struct Heading {
  double theta0 = 0.0;    ///< the definition's theta [rad]
  double wrapped0 = 0.0;  ///< the wrapped angle at the start [rad]
  double wrapped = 0.0;   ///< the wrapped angle after the last step [rad]
  double turns = 0.0;     ///< whole turns crossed since the start
  double theta = 0.0;     ///< unwrapped heading [rad]
};

/// One body as ODE holds it: a geom, and for a dynamic body its body and Plane2D joint
/// (both destroyed with the world).
struct OdeBody {
  std::unique_ptr<dxGeom, GeomDeleter> geom;
  dBodyID body = nullptr;
};

/// Two bodies that may touch (a dynamic; b fixed, or dynamic and added after a) and the
/// surface they meet with.
struct BodyPair {
  std::size_t a = 0;
  std::size_t b = 0;
  double mu = 0.0;      ///< combined_friction(f_a, f_b)
  double bounce = 0.0;  ///< sqrt(r_a r_b)
};

/// One planar contact point of the last step (twins merged), with its joint's feedback.
struct ContactRecord {
  BodyId a{};
  BodyId b{};
  Vec2 point{};
  Vec2 ode_normal{};  ///< ODE's normal: from geom b to geom a
  double depth = 0.0;
  std::size_t pair = 0;      ///< index into OdeWorld::pairs_
  std::size_t feedback = 0;  ///< index into OdeWorld::feedback_
};

class OdeWorld final : public World {
 public:
  explicit OdeWorld(const OdeSettings& settings) : settings_(settings) {
    ensure_ode();
    threading_.reset(dThreadingAllocateSelfThreadedImplementation());
    if (!threading_) throw RunError("ode: could not allocate a threading implementation");
    rebuild();
  }

  ~OdeWorld() override {
    ensure_ode();  // the destroying thread may not have stepped
    destroy();
    if (failed_) retire_threading();
  }

  BodyId add_body(const BodyDef& def) override {
    validate_body_def(def);
    ensure_ode();
    defs_.push_back(def);
    headings_.emplace_back();
    create(defs_.size() - 1);
    update_pairs();
    return BodyId{static_cast<std::uint32_t>(defs_.size() - 1)};
  }

  void set_gravity(Vec2 gravity) override {
    gravity_ = gravity;
    dWorldSetGravity(world_.get(), gravity.x, gravity.y, 0.0);
  }

  void apply_wrench(BodyId id, const Wrench& w) override {
    const OdeBody& b = at(id);
    if (b.body == nullptr) return;  // as Box2D: no effect on fixed bodies
    dBodyAddForce(b.body, w.fx, w.fy, 0.0);
    dBodyAddTorque(b.body, 0.0, 0.0, w.torque);
  }

  void step(double dt) override;

  Pose pose(BodyId id) const override {
    const OdeBody& b = at(id);
    if (b.body == nullptr) return defs_[id.index].pose;
    const dReal* p = dBodyGetPosition(b.body);
    return Pose{p[0], p[1], headings_[id.index].theta};
  }

  Twist velocity(BodyId id) const override {
    const OdeBody& b = at(id);
    if (b.body == nullptr) return Twist{};
    const dReal* v = dBodyGetLinearVel(b.body);
    return Twist{v[0], v[1], dBodyGetAngularVel(b.body)[2]};
  }

  ContactSummary contact_summary() const override {
    ContactSummary summary;
    for (const ContactRecord& r : records_) {
      ++summary.count;
      summary.max_penetration = std::max(summary.max_penetration, r.depth);
      summary.total_normal_impulse += normal_impulse(r);
    }
    return summary;
  }

  void contacts(std::vector<ContactPoint>& out) const override {
    out.clear();
    for (const ContactRecord& r : records_) {
      ContactPoint c;
      c.body_a = r.a;
      c.body_b = r.b;
      c.point = r.point;
      c.normal = Vec2{-r.ode_normal.x, -r.ode_normal.y};
      c.normal_impulse = normal_impulse(r);
      c.penetration = r.depth;
      out.push_back(c);
    }
  }

  void reset() override;

  const Capabilities& capabilities() const override { return kOdeCapabilities; }
  std::size_t body_count() const override { return defs_.size(); }

 private:
  void rebuild();
  void destroy();
  void retire_threading();
  void create(std::size_t i);
  void place(std::size_t i);
  void update_pairs();
  void collide();
  void add_pair_contacts(std::size_t pair);
  void run_solver(double dt);
  void after_step();
  void update_heading(std::size_t i, const dReal* q);

  double normal_impulse(const ContactRecord& r) const {
    const dJointFeedback& f = feedback_[r.feedback];
    // f1 is the force on geom a's body, which ODE's normal points into
    return (f.f1[0] * r.ode_normal.x + f.f1[1] * r.ode_normal.y) * last_dt_;
  }

  const OdeBody& at(BodyId id) const {
    if (id.index >= bodies_.size()) throw RunError("ode: no body with this id");
    return bodies_[id.index];
  }

  OdeSettings settings_;
  Vec2 gravity_{};
  std::vector<BodyDef> defs_;
  std::vector<Heading> headings_;
  std::vector<OdeBody> bodies_;  // per BodyId; destroyed before world_
  std::vector<BodyPair> pairs_;  // every pair that may touch, in collision order
  // this world's own (single-threaded) step scheduler: ODE's default one is process-wide
  std::unique_ptr<dxThreadingImplementation, ThreadingDeleter> threading_;
  std::unique_ptr<dxJointGroup, GroupDeleter> contact_group_;
  std::unique_ptr<dxWorld, WorldDeleter> world_;  // destroyed before threading_
  std::vector<dContactGeom> buffer_ = std::vector<dContactGeom>(kMaxContactsPerPair);
  std::vector<ContactRecord> records_;
  std::vector<dJointFeedback> feedback_;
  double last_dt_ = 0.0;
  unsigned long quickstep_seed_ = 0;  // this world's own dRand seed (QuickStep only)
  bool diverged_ = false;             // a step produced a non-finite state: until reset()
  bool failed_ = false;               // an ODE error interrupted a step: rebuilt by reset()
};

// An error thrown out of a step leaves jobs in the threading implementation's list, and
// freeing it then fails ODE's assertion "m_job_list == NULL", whose handler throws from a
// destructor (std::terminate: found by the Python call-order test). Such an implementation
// is kept instead, never freed: a small cost once per failed step, which ODE's errors make
// rare. Kept reachable (not leaked) so that LeakSanitizer's tests stay quiet about it.
void OdeWorld::retire_threading() {
  static std::mutex mutex;
  static std::vector<dxThreadingImplementation*> retired;
  const std::lock_guard<std::mutex> lock(mutex);
  retired.push_back(threading_.release());
}

void OdeWorld::destroy() {
  records_.clear();
  bodies_.clear();  // geoms first; bodies and joints go with the world
  contact_group_.reset();
  world_.reset();
}

void OdeWorld::rebuild() {
  destroy();
  world_.reset(dWorldCreate());
  contact_group_.reset(dJointGroupCreate(0));
  dxWorld* w = world_.get();
  dWorldSetStepThreadingImplementation(w, dThreadingImplementationGetFunctions(threading_.get()),
                                       threading_.get());
  dWorldSetGravity(w, gravity_.x, gravity_.y, 0.0);
  dWorldSetERP(w, settings_.erp);
  dWorldSetCFM(w, settings_.cfm);
  dWorldSetContactMaxCorrectingVel(w, settings_.max_correcting_vel);
  dWorldSetContactSurfaceLayer(w, settings_.surface_layer);
  dWorldSetQuickStepNumIterations(w, settings_.quickstep_iterations);
  dWorldSetAutoDisableFlag(w, 0);
  dWorldSetLinearDamping(w, 0.0);
  dWorldSetAngularDamping(w, 0.0);
  for (std::size_t i = 0; i < defs_.size(); ++i) create(i);
  quickstep_seed_ = 0;
  diverged_ = false;
  failed_ = false;
}

/// Creates body i (its geom, and for a dynamic body its body and Plane2D joint).
void OdeWorld::create(std::size_t i) {
  const BodyDef& def = defs_[i];
  const BoxShape& s = def.shape;
  OdeBody b;
  b.geom.reset(
      dCreateBox(nullptr, 2.0 * s.half_width, 2.0 * s.half_height, 2.0 * z_half_thickness(s)));
  dGeomSetData(b.geom.get(), reinterpret_cast<void*>(i));
  if (def.type == BodyType::dynamic) {
    b.body = dBodyCreate(world_.get());
    const double inertia = box_inertia(s, def.mass);
    dMass mass;
    dMassSetParameters(&mass, def.mass, 0.0, 0.0, 0.0, inertia, inertia, inertia, 0.0, 0.0, 0.0);
    dBodySetMass(b.body, &mass);
    dBodySetAutoDisableFlag(b.body, 0);
    dBodySetFiniteRotationMode(b.body, 1);
    dBodySetGyroscopicMode(b.body, 0);
    dBodySetDamping(b.body, 0.0, 0.0);
    dGeomSetBody(b.geom.get(), b.body);
    dJointID plane = dJointCreatePlane2D(world_.get(), nullptr);
    dJointAttach(plane, b.body, nullptr);
  }
  bodies_.push_back(std::move(b));  // i == bodies_.size(): bodies are created in order
  place(i);
}

/// Puts body i at its definition's pose and velocity, with no force on it.
void OdeWorld::place(std::size_t i) {
  const BodyDef& def = defs_[i];
  const OdeBody& b = bodies_[i];
  dQuaternion q;
  quaternion_about_z(def.pose.theta, q);
  if (b.body != nullptr) {
    dBodySetPosition(b.body, def.pose.x, def.pose.y, 0.0);
    dBodySetQuaternion(b.body, q);
    dBodySetLinearVel(b.body, def.velocity.vx, def.velocity.vy, 0.0);
    dBodySetAngularVel(b.body, 0.0, 0.0, def.velocity.omega);
    dBodySetForce(b.body, 0.0, 0.0, 0.0);
    dBodySetTorque(b.body, 0.0, 0.0, 0.0);
  } else {
    dGeomSetPosition(b.geom.get(), def.pose.x, def.pose.y, 0.0);
    dGeomSetQuaternion(b.geom.get(), q);
  }
  Heading& h = headings_[i];
  h.theta0 = def.pose.theta;
  h.wrapped0 = wrapped_angle(b.body != nullptr ? dBodyGetQuaternion(b.body) : q);
  h.wrapped = h.wrapped0;
  h.turns = 0.0;
  h.theta = h.theta0;
}

void OdeWorld::reset() {
  ensure_ode();
  if (failed_) {
    destroy();
    retire_threading();
    threading_.reset(dThreadingAllocateSelfThreadedImplementation());
    if (!threading_) throw RunError("ode: could not allocate a threading implementation");
    rebuild();  // an error may have left ODE's step memory in use
  } else {
    for (std::size_t i = 0; i < defs_.size(); ++i) place(i);
    dJointGroupEmpty(contact_group_.get());
    quickstep_seed_ = 0;
    diverged_ = false;
  }
  records_.clear();
  last_dt_ = 0.0;
}

void OdeWorld::step(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw InputError("ode: step(dt) needs a finite dt > 0");
  }
  if (failed_) {
    throw RunError("ode: an earlier step failed; reset() the world before stepping again");
  }
  if (diverged_) return;  // the state stays non-finite until reset()
  ensure_ode();
  try {
    collide();
    run_solver(dt);
  } catch (...) {
    failed_ = true;
    throw;
  }
  last_dt_ = dt;
  after_step();
}

/// Lists the pairs that may touch: each dynamic body (in the order added) with every fixed
/// body and every later dynamic one, in body order.
void OdeWorld::update_pairs() {
  pairs_.clear();
  for (std::size_t a = 0; a < defs_.size(); ++a) {
    if (defs_[a].type != BodyType::dynamic) continue;
    for (std::size_t b = 0; b < defs_.size(); ++b) {
      const bool other_fixed = defs_[b].type == BodyType::fixed;
      if (b == a || (!other_fixed && b < a)) continue;  // each dynamic pair once
      const BodyDef& da = defs_[a];
      const BodyDef& db = defs_[b];
      pairs_.push_back(BodyPair{a, b, combined_friction(da.friction, db.friction),
                                std::sqrt(da.restitution * db.restitution)});
    }
  }
}

/// Finds the contacts at the current poses and makes one contact joint per planar point.
void OdeWorld::collide() {
  dJointGroupEmpty(contact_group_.get());
  records_.clear();
  for (std::size_t p = 0; p < pairs_.size(); ++p) add_pair_contacts(p);
  // every record's feedback slot exists before any joint points into the vector
  if (feedback_.size() < records_.size()) feedback_.resize(records_.size());
  for (std::size_t k = 0; k < records_.size(); ++k) {
    const ContactRecord& r = records_[k];
    const BodyPair& pair = pairs_[r.pair];
    dContact c{};
    c.surface.mode = dContactFDir1 | dContactMu2;
    if (settings_.coulomb_friction) c.surface.mode |= dContactApprox1;
    c.surface.mu = pair.mu;
    c.surface.mu2 = 0.0;  // no friction along z
    if (pair.bounce > 0.0) {
      c.surface.mode |= dContactBounce;
      c.surface.bounce = pair.bounce;
      c.surface.bounce_vel = settings_.bounce_velocity;
    }
    c.geom.pos[0] = r.point.x;
    c.geom.pos[1] = r.point.y;
    c.geom.pos[2] = 0.0;
    c.geom.normal[0] = r.ode_normal.x;
    c.geom.normal[1] = r.ode_normal.y;
    c.geom.normal[2] = 0.0;
    c.geom.depth = r.depth;
    c.geom.g1 = bodies_[pair.a].geom.get();
    c.geom.g2 = bodies_[pair.b].geom.get();
    c.fdir1[0] = -r.ode_normal.y;  // the in-plane tangent
    c.fdir1[1] = r.ode_normal.x;
    c.fdir1[2] = 0.0;
    dJointID j = dJointCreateContact(world_.get(), contact_group_.get(), &c);
    dJointAttach(j, bodies_[pair.a].body, bodies_[pair.b].body);
    dJointSetFeedback(j, &feedback_[k]);
    records_[k].feedback = k;
  }
}

/// Appends the planar contact points of pairs_[pair], twins merged.
void OdeWorld::add_pair_contacts(std::size_t pair) {
  const std::size_t a = pairs_[pair].a, b = pairs_[pair].b;
  const int limit = std::min(settings_.contacts_per_pair, kMaxContactsPerPair);
  const int n = dCollide(bodies_[a].geom.get(), bodies_[b].geom.get(), limit, buffer_.data(),
                         sizeof(dContactGeom));
  const std::size_t first = records_.size();
  for (int k = 0; k < n; ++k) {
    const dContactGeom& g = buffer_[static_cast<std::size_t>(k)];
    const Vec2 p{g.pos[0], g.pos[1]};
    auto twin = std::find_if(records_.begin() + static_cast<std::ptrdiff_t>(first), records_.end(),
                             [&p](const ContactRecord& r) {
                               return std::abs(r.point.x - p.x) <= kPlanarMergeDistance &&
                                      std::abs(r.point.y - p.y) <= kPlanarMergeDistance;
                             });
    if (twin != records_.end()) {
      twin->depth = std::max(twin->depth, static_cast<double>(g.depth));
      continue;
    }
    // the normal in the plane, made unit (dBoxBox's has no z part here)
    const double len = std::hypot(g.normal[0], g.normal[1]);
    if (!(len > 0.0)) continue;
    ContactRecord r;
    r.a = BodyId{static_cast<std::uint32_t>(a)};
    r.b = BodyId{static_cast<std::uint32_t>(b)};
    r.point = p;
    r.ode_normal = Vec2{g.normal[0] / len, g.normal[1] / len};
    r.depth = std::max(0.0, static_cast<double>(g.depth));
    r.pair = pair;
    records_.push_back(r);
  }
}

void OdeWorld::run_solver(double dt) {
  if (!settings_.quickstep) {
    if (dWorldStep(world_.get(), dt) == 0) throw RunError("ode: dWorldStep ran out of memory");
    return;
  }
  // this world's own sequence of dRandInt, whatever other worlds do
  std::lock_guard<std::mutex> lock(quickstep_mutex());
  dRandSetSeed(quickstep_seed_);
  const int ok = dWorldQuickStep(world_.get(), dt);
  quickstep_seed_ = dRandGetSeed();
  if (ok == 0) throw RunError("ode: dWorldQuickStep ran out of memory");
}

/// Re-projects every dynamic body onto the plane, unwraps its heading and watches for
/// divergence.
void OdeWorld::after_step() {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    dBodyID b = bodies_[i].body;
    if (b == nullptr) continue;
    if (settings_.drift_correction) {
      const dReal* q = dBodyGetQuaternion(b);
      const double norm = std::hypot(q[0], q[3]);
      dQuaternion planar{q[0] / norm, 0.0, 0.0, q[3] / norm};
      dBodySetQuaternion(b, planar);
      const dReal* w = dBodyGetAngularVel(b);
      dBodySetAngularVel(b, 0.0, 0.0, w[2]);
      const dReal* p = dBodyGetPosition(b);
      dBodySetPosition(b, p[0], p[1], 0.0);
      const dReal* v = dBodyGetLinearVel(b);
      dBodySetLinearVel(b, v[0], v[1], 0.0);
    }
    const dReal* p = dBodyGetPosition(b);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(v[0]) ||
        !std::isfinite(v[1]) || !std::isfinite(w[2])) {
      diverged_ = true;
      headings_[i].theta = std::nan("");
      continue;
    }
    update_heading(i, dBodyGetQuaternion(b));
  }
}

void OdeWorld::update_heading(std::size_t i, const dReal* q) {
  Heading& h = headings_[i];
  const double w = wrapped_angle(q);
  // |omega dt| < pi per step, so a jump above pi is a wrap
  const double jump = w - h.wrapped;
  if (jump > std::numbers::pi) {
    h.turns -= 1.0;
  } else if (jump < -std::numbers::pi) {
    h.turns += 1.0;
  }
  h.wrapped = w;
  h.theta = h.theta0 + (w - h.wrapped0) + kTwoPi * h.turns;
}

}  // namespace

BackendEntry ode_backend() {
  BackendEntry e;
  e.name = "ode";
  e.description = "ODE 0.16.2: double, Dantzig LCP, Plane2D joints, Coulomb friction";
  const OdeSettings d;
  e.settings = {
      bool_param("quickstep", d.quickstep,
                 "dWorldQuickStep (projected Gauss-Seidel; its steps are serialised across "
                 "threads to keep each world's random row order its own) instead of dWorldStep "
                 "(Dantzig LCP) [bool]"),
      integer_param("quickstep_iterations", d.quickstep_iterations, 1, 10000,
                    "QuickStep sweeps per step (ODE's default 20)"),
      real_param("erp", d.erp, 0.0, 1.0,
                 "fraction of a contact's (and the plane joint's) error removed per step [1] "
                 "(ODE's 0.2)"),
      real_param("cfm", d.cfm, 0.0, 1.0,
                 "constraint force mixing: softness of every constraint row (ODE's 1e-10 in "
                 "double precision)"),
      real_param("max_correcting_vel", d.max_correcting_vel, 0.0, 1e6,
                 "largest separating velocity [m/s] a contact's push-out may ask for (ODE's is "
                 "unbounded: erp depth / dt, which survives as a bounce)"),
      real_param("surface_layer", d.surface_layer, 0.0, 1.0,
                 "depth [m] a contact may sink before it is pushed out (ODE's 0)"),
      integer_param("contacts_per_pair", d.contacts_per_pair, 1, kMaxContactsPerPair,
                    "the most points dCollide returns for one pair, before twins at +z and -z "
                    "are merged (4 keeps every twin of a face contact)"),
      bool_param("coulomb_friction", d.coulomb_friction,
                 "friction limit mu x normal force (dContactApprox1); false: ODE's default, a "
                 "constant limit of mu newtons [bool]"),
      bool_param("drift_correction", d.drift_correction,
                 "re-project every body onto the plane after each step (orientation about z "
                 "only, no tilt rates, z = vz = 0); Plane2D does not correct the orientation "
                 "[bool]"),
      real_param("bounce_velocity", d.bounce_velocity, 0.0, 1e3,
                 "least approach speed [m/s] for restitution to apply (bodies with restitution "
                 "> 0 only)"),
  };
  e.make = [](const ParamSet& values) -> std::unique_ptr<World> {
    OdeSettings s;
    s.quickstep = values.boolean("quickstep");
    s.quickstep_iterations = values.integer("quickstep_iterations");
    s.erp = values.real("erp");
    s.cfm = values.real("cfm");
    s.max_correcting_vel = values.real("max_correcting_vel");
    s.surface_layer = values.real("surface_layer");
    s.contacts_per_pair = values.integer("contacts_per_pair");
    s.coulomb_friction = values.boolean("coulomb_friction");
    s.drift_correction = values.boolean("drift_correction");
    s.bounce_velocity = values.real("bounce_velocity");
    return std::make_unique<OdeWorld>(s);
  };
  return e;
}

}  // namespace peglab
