// The raw ODE loop: what the ode adapter (backends/ode/src/ode_world.cpp) and RolloutRunner
// do for the peg scene, with nothing in between. Same bodies in the same order (left wall,
// right wall, floor, peg; tasks/peg_insertion defaults) as prisms of half thickness hw + hh,
// exact mass and inertia, a Plane2D joint, finite rotation, no gyroscopic term, no
// auto-disable; the adapter's default world settings (erp 0.2, cfm 1e-10, push-out capped at
// 0.1 m/s); per step: dCollide of the peg with each fixed box (4 points at most), twins at
// +z and -z merged into one point at z = 0, one contact joint each (Coulomb friction
// sqrt(0.3 x 0.3) along the in-plane tangent, none along z), dWorldStep, then the re-projection
// onto the plane; the heading unwrapped from 2 atan2(q3, q0). Reset in place per episode. The
// PD wrench (K = 1, D = 0.5 towards (0, -9, -pi/2)) is computed once per control step and
// applied before each of the substeps.
#include <ode/ode.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "peglab/bench/raw_ode.hpp"

namespace peglab::bench {
namespace {

static_assert(sizeof(dReal) == sizeof(double), "the raw loop needs ODE's double build");

// tasks/peg_insertion defaults (PegInsertionConfig)
constexpr double kPegLength = 4.0, kPegWidth = 1.0, kPegMass = 0.0625;
constexpr double kFriction = 0.3;
constexpr double kSlotWidth = 1.1, kSlotDepth = 3.0, kSlotFloorY = -11.0, kWallWidth = 5.0;
constexpr double kStartX = 0.0, kStartY = 4.0, kStartTheta = 0.0;
constexpr double kGoal[3] = {0.0, -9.0, -1.5707963267948966};
constexpr int kHorizon = 300;
constexpr double kControlPeriod = 0.02;
constexpr double kStiffness = 1.0, kDamping = 0.5;
// the adapter's defaults
constexpr double kErp = 0.2, kCfm = 1e-10, kMaxCorrectingVel = 0.1;
constexpr int kContactsPerPair = 4;
constexpr double kMerge = 1e-7;

double wrapped_angle(const dReal* q) {
  double a = 2.0 * std::atan2(q[3], q[0]);
  if (a > std::numbers::pi) a -= 2.0 * std::numbers::pi;
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

struct Point {
  double x, y, nx, ny, depth;
};

}  // namespace

struct RawPegOde::Impl {
  Impl() {
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
    threading = dThreadingAllocateSelfThreadedImplementation();
    world = dWorldCreate();
    dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading),
                                         threading);
    group = dJointGroupCreate(0);
    dWorldSetGravity(world, 0.0, 0.0, 0.0);
    dWorldSetERP(world, kErp);
    dWorldSetCFM(world, kCfm);
    dWorldSetContactMaxCorrectingVel(world, kMaxCorrectingVel);
    dWorldSetContactSurfaceLayer(world, 0.0);
    dWorldSetAutoDisableFlag(world, 0);
    dWorldSetLinearDamping(world, 0.0);
    dWorldSetAngularDamping(world, 0.0);
    const double half_slot = 0.5 * kSlotWidth;
    const double boxes[3][4] = {{0.5 * kWallWidth, 0.5 * kSlotDepth,
                                 -(half_slot + 0.5 * kWallWidth), kSlotFloorY + 0.5 * kSlotDepth},
                                {0.5 * kWallWidth, 0.5 * kSlotDepth, half_slot + 0.5 * kWallWidth,
                                 kSlotFloorY + 0.5 * kSlotDepth},
                                {half_slot + kWallWidth, 0.5, 0.0, kSlotFloorY - 0.5}};
    for (int i = 0; i < 3; ++i) {
      const double* b = boxes[i];
      walls[i] = dCreateBox(nullptr, 2.0 * b[0], 2.0 * b[1], 2.0 * (b[0] + b[1]));
      dGeomSetPosition(walls[i], b[2], b[3], 0.0);
      dQuaternion q{1.0, 0.0, 0.0, 0.0};
      dGeomSetQuaternion(walls[i], q);
    }
    const double hw = 0.5 * kPegLength, hh = 0.5 * kPegWidth;
    peg_geom = dCreateBox(nullptr, 2.0 * hw, 2.0 * hh, 2.0 * (hw + hh));
    peg = dBodyCreate(world);
    const double inertia = kPegMass * (4.0 * hw * hw + 4.0 * hh * hh) / 12.0;
    dMass mass;
    dMassSetParameters(&mass, kPegMass, 0.0, 0.0, 0.0, inertia, inertia, inertia, 0.0, 0.0, 0.0);
    dBodySetMass(peg, &mass);
    dBodySetAutoDisableFlag(peg, 0);
    dBodySetFiniteRotationMode(peg, 1);
    dBodySetGyroscopicMode(peg, 0);
    dBodySetDamping(peg, 0.0, 0.0);
    dGeomSetBody(peg_geom, peg);
    dJointAttach(dJointCreatePlane2D(world, nullptr), peg, nullptr);
    feedback.resize(16);
  }
  ~Impl() {
    for (dGeomID g : walls) dGeomDestroy(g);
    dGeomDestroy(peg_geom);
    dJointGroupDestroy(group);
    dWorldDestroy(world);
    dThreadingFreeImplementation(threading);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void start() {
    dQuaternion q{std::cos(0.5 * kStartTheta), 0.0, 0.0, std::sin(0.5 * kStartTheta)};
    dBodySetPosition(peg, kStartX, kStartY, 0.0);
    dBodySetQuaternion(peg, q);
    dBodySetLinearVel(peg, 0.0, 0.0, 0.0);
    dBodySetAngularVel(peg, 0.0, 0.0, 0.0);
    dBodySetForce(peg, 0.0, 0.0, 0.0);
    dBodySetTorque(peg, 0.0, 0.0, 0.0);
    dJointGroupEmpty(group);
    wrapped0 = wrapped_angle(dBodyGetQuaternion(peg));
    last = wrapped0;
    turns = 0.0;
  }

  void collide() {
    dJointGroupEmpty(group);
    points.clear();
    for (dGeomID wall : walls) {
      const std::size_t first = points.size();
      const int n = dCollide(peg_geom, wall, kContactsPerPair, buffer.data(), sizeof(dContactGeom));
      for (int k = 0; k < n; ++k) {
        const dContactGeom& g = buffer[static_cast<std::size_t>(k)];
        auto twin = std::find_if(points.begin() + static_cast<std::ptrdiff_t>(first), points.end(),
                                 [&g](const Point& p) {
                                   return std::abs(p.x - g.pos[0]) <= kMerge &&
                                          std::abs(p.y - g.pos[1]) <= kMerge;
                                 });
        if (twin != points.end()) {
          twin->depth = std::max(twin->depth, static_cast<double>(g.depth));
          continue;
        }
        const double len = std::hypot(g.normal[0], g.normal[1]);
        if (!(len > 0.0)) continue;
        points.push_back({g.pos[0], g.pos[1], g.normal[0] / len, g.normal[1] / len,
                          std::max(0.0, static_cast<double>(g.depth))});
      }
      for (std::size_t k = first; k < points.size(); ++k) {
        const Point& p = points[k];
        dContact c{};
        c.surface.mode = dContactFDir1 | dContactMu2 | dContactApprox1;
        c.surface.mu = std::sqrt(kFriction * kFriction);
        c.surface.mu2 = 0.0;
        c.geom.pos[0] = p.x, c.geom.pos[1] = p.y, c.geom.pos[2] = 0.0;
        c.geom.normal[0] = p.nx, c.geom.normal[1] = p.ny, c.geom.normal[2] = 0.0;
        c.geom.depth = p.depth;
        c.geom.g1 = peg_geom;
        c.geom.g2 = wall;
        c.fdir1[0] = -p.ny, c.fdir1[1] = p.nx, c.fdir1[2] = 0.0;
        dJointID j = dJointCreateContact(world, group, &c);
        dJointAttach(j, peg, nullptr);
        dJointSetFeedback(j, &feedback[k]);
      }
    }
  }

  void after_step() {
    const dReal* q = dBodyGetQuaternion(peg);
    const double norm = std::hypot(q[0], q[3]);
    dQuaternion planar{q[0] / norm, 0.0, 0.0, q[3] / norm};
    dBodySetQuaternion(peg, planar);
    const dReal* w = dBodyGetAngularVel(peg);
    dBodySetAngularVel(peg, 0.0, 0.0, w[2]);
    const dReal* p = dBodyGetPosition(peg);
    dBodySetPosition(peg, p[0], p[1], 0.0);
    const dReal* v = dBodyGetLinearVel(peg);
    dBodySetLinearVel(peg, v[0], v[1], 0.0);
    const double a = wrapped_angle(dBodyGetQuaternion(peg));
    if (a - last > std::numbers::pi) {
      turns -= 1.0;
    } else if (a - last < -std::numbers::pi) {
      turns += 1.0;
    }
    last = a;
    theta = kStartTheta + (a - wrapped0) + 2.0 * std::numbers::pi * turns;
  }

  void observe(double* s) const {
    const dReal* p = dBodyGetPosition(peg);
    const dReal* v = dBodyGetLinearVel(peg);
    s[0] = p[0], s[1] = p[1], s[2] = theta;
    s[3] = v[0], s[4] = v[1], s[5] = dBodyGetAngularVel(peg)[2];
  }

  void episode(double* final_state) {
    start();
    theta = kStartTheta;
    const double dt = kControlPeriod / substeps;
    double s[6] = {};
    for (int t = 0; t < kHorizon; ++t) {
      observe(s);
      double a[3];
      for (int d = 0; d < 3; ++d) a[d] = -kStiffness * (s[d] - kGoal[d]) - kDamping * s[d + 3];
      for (int k = 0; k < substeps; ++k) {
        dBodyAddForce(peg, a[0], a[1], 0.0);  // ODE zeroes the accumulators after each step
        dBodyAddTorque(peg, 0.0, 0.0, a[2]);
        collide();
        dWorldStep(world, dt);
        after_step();
      }
    }
    if (final_state != nullptr) observe(final_state);
  }

  int substeps = 32;
  dThreadingImplementationID threading = nullptr;
  dWorldID world = nullptr;
  dJointGroupID group = nullptr;
  std::array<dGeomID, 3> walls{};
  dGeomID peg_geom = nullptr;
  dBodyID peg = nullptr;
  std::array<dContactGeom, 16> buffer{};
  std::vector<Point> points;
  std::vector<dJointFeedback> feedback;
  double wrapped0 = 0.0, last = 0.0, turns = 0.0, theta = 0.0;
};

RawPegOde::RawPegOde(int substeps) : impl_(std::make_unique<Impl>()) { impl_->substeps = substeps; }
RawPegOde::~RawPegOde() = default;

double RawPegOde::run(int episodes, double* final_state) {
  const auto start = std::chrono::steady_clock::now();
  for (int e = 0; e < episodes; ++e) impl_->episode(e + 1 == episodes ? final_state : nullptr);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace peglab::bench
