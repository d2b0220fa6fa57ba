// Box2D 2.4.1 adapter.
//
// Box2D already gives most of peglab's semantics: forces are cleared after each Step,
// friction combines as sqrt(f1 f2) (b2MixFriction, peglab's rule) and the body angle
// is the unwrapped sweep angle. What the adapter adds:
// - corners are sharp, as Bullet's and MuJoCo's boxes: each polygon's radius (the skin Box2D
//   keeps around it, b2_polygonRadius = 0.01 m unless set) is corner_radius, 0 by default,
//   and the polygon is shrunk by it, so that bodies touch at their defined boxes with any
//   radius (without the shrink two touching boxes stay 2 r apart). A face contact's points
//   then sit at the shrunk polygon's corners, r inside the box's, and corner contacts are
//   solved on the shrunk polygon; with Box2D's 0.01 that was the residual between engines
//   after refinement: on the peg task
//   Box2D and Bullet then ended 0.016 apart at 256 substeps (the edge case of README
//   "Physics step"), 0.0015 with sharp corners, halving with each halving of dt;
// - continuous collision (time-of-impact sub-stepping of dynamic-vs-fixed contacts) is off
//   by default, as Bullet's box-box and MuJoCo have none: from 16 substeps on it changes no
//   outcome on the peg task's value grid, and at coarser steps it is an engine-specific
//   cure of the coarse step that the others lack (docs/physics-step.md). It needs
//   corner_radius > 0: Box2D's time of impact aims at a separation inside the skin and
//   misses impacts between sharp polygons, so that combination is refused;
// - mass and inertia are set exactly with SetMassData rather than derived from density;
// - sleeping is disabled on every body;
// - reset() rebuilds the b2World from the stored definitions, because an in-place reset
//   keeps contact warm-starting caches and is then not bit-identical to the first run;
// - Box2D registers its contact functions lazily on the first contact, which races when
//   worlds on several threads meet their first contact together; the factory makes one
//   contact on the calling thread first.
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "peglab/backends/box2d.hpp"
#include "peglab/core/errors.hpp"

namespace peglab {
namespace {

struct Box2dSettings {
  int velocity_iterations = 8;
  int position_iterations = 3;
  // both chosen by the refinement study (docs/physics-step.md): Box2D's own defaults
  // are true and b2_polygonRadius
  bool continuous_collision = false;
  double corner_radius = 0.0;
};

Capabilities box2d_capabilities(const Box2dSettings& s) {
  return Capabilities{
      .reports_penetration = true,
      .exact_reset = true,
      .double_precision = false,
      .contact_skin = 0.0,  // compensated: polygons are shrunk by their radius
      .position_tolerance = 2.0 * b2_linearSlop,
      // what is left after the radius is taken off must stay a polygon
      .min_half_extent = std::max(2.0 * s.corner_radius, 2.0 * b2_linearSlop),
      .contact_model = s.corner_radius > 0.0
                           ? "sequential impulses, float, polygons shrunk by a rounding radius"
                           : "sequential impulses, float, sharp polygons",
  };
}

void initialise_contact_registry_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    b2World world(b2Vec2(0.0f, 0.0f));
    b2PolygonShape box;
    box.SetAsBox(0.5f, 0.5f);
    for (float x : {0.0f, 0.5f}) {
      b2BodyDef def;
      def.type = b2_dynamicBody;
      def.position.Set(x, 0.0f);
      world.CreateBody(&def)->CreateFixture(&box, 1.0f);
    }
    world.Step(0.01f, 1, 1);
  });
}

class Box2dWorld final : public World {
 public:
  explicit Box2dWorld(const Box2dSettings& settings)
      : settings_(settings), capabilities_(box2d_capabilities(settings)) {
    rebuild();
  }

  BodyId add_body(const BodyDef& def) override {
    validate_body_def(def);
    // the shrunk polygon needs some size left (Box2D asserts on a degenerate one)
    if (std::min(def.shape.half_width, def.shape.half_height) < capabilities_.min_half_extent) {
      throw InputError("box2d: body '" + def.name +
                       "' needs half extents >= " + std::to_string(capabilities_.min_half_extent) +
                       " m (each polygon is shrunk by box2d.corner_radius and must stay a "
                       "polygon)");
    }
    defs_.push_back(def);
    bodies_.push_back(create(def));
    return BodyId{static_cast<std::uint32_t>(defs_.size() - 1)};
  }

  void set_gravity(Vec2 gravity) override {
    gravity_ = gravity;
    world_->SetGravity(b2Vec2(static_cast<float>(gravity.x), static_cast<float>(gravity.y)));
  }

  void apply_wrench(BodyId id, const Wrench& w) override {
    b2Body* body = at(id);
    body->ApplyForceToCenter(b2Vec2(static_cast<float>(w.fx), static_cast<float>(w.fy)), true);
    body->ApplyTorque(static_cast<float>(w.torque), true);
  }

  void step(double dt) override {
    world_->Step(static_cast<float>(dt), settings_.velocity_iterations,
                 settings_.position_iterations);
  }

  Pose pose(BodyId id) const override {
    const b2Body* body = at(id);
    const b2Vec2 p = body->GetPosition();
    return Pose{p.x, p.y, body->GetAngle()};
  }

  Twist velocity(BodyId id) const override {
    const b2Body* body = at(id);
    const b2Vec2 v = body->GetLinearVelocity();
    return Twist{v.x, v.y, body->GetAngularVelocity()};
  }

  ContactSummary contact_summary() const override {
    ContactSummary summary;
    for (b2Contact* c = world_->GetContactList(); c != nullptr; c = c->GetNext()) {
      if (!c->IsTouching()) continue;
      const b2Manifold* m = c->GetManifold();
      b2WorldManifold wm;
      c->GetWorldManifold(&wm);
      for (int i = 0; i < m->pointCount; ++i) {
        ++summary.count;
        summary.max_penetration = std::max(summary.max_penetration,
                                           std::max(0.0, -static_cast<double>(wm.separations[i])));
        summary.total_normal_impulse += m->points[i].normalImpulse;
      }
    }
    return summary;
  }

  void contacts(std::vector<ContactPoint>& out) const override {
    out.clear();
    for (b2Contact* c = world_->GetContactList(); c != nullptr; c = c->GetNext()) {
      if (!c->IsTouching()) continue;
      const b2Manifold* m = c->GetManifold();
      b2WorldManifold wm;
      c->GetWorldManifold(&wm);
      const BodyId a = id_of(c->GetFixtureA()->GetBody());
      const BodyId b = id_of(c->GetFixtureB()->GetBody());
      for (int i = 0; i < m->pointCount; ++i) {
        ContactPoint p;
        p.body_a = a;
        p.body_b = b;
        p.point = Vec2{wm.points[i].x, wm.points[i].y};
        p.normal = Vec2{wm.normal.x, wm.normal.y};
        p.normal_impulse = m->points[i].normalImpulse;
        p.penetration = std::max(0.0, -static_cast<double>(wm.separations[i]));
        out.push_back(p);
      }
    }
  }

  void reset() override { rebuild(); }

  const Capabilities& capabilities() const override { return capabilities_; }
  std::size_t body_count() const override { return defs_.size(); }

 private:
  b2Body* create(const BodyDef& def) {
    b2BodyDef bd;
    bd.type = def.type == BodyType::dynamic ? b2_dynamicBody : b2_staticBody;
    bd.position.Set(static_cast<float>(def.pose.x), static_cast<float>(def.pose.y));
    bd.angle = static_cast<float>(def.pose.theta);
    bd.linearVelocity.Set(static_cast<float>(def.velocity.vx), static_cast<float>(def.velocity.vy));
    bd.angularVelocity = static_cast<float>(def.velocity.omega);
    bd.allowSleep = false;
    b2Body* body = world_->CreateBody(&bd);
    body->GetUserData().pointer = static_cast<uintptr_t>(bodies_.size());

    // the polygon is shrunk by the radius Box2D keeps around it, so that the surface it
    // collides with is the defined box (its corners rounded by that radius)
    const double r = settings_.corner_radius;
    b2PolygonShape shape;
    shape.SetAsBox(static_cast<float>(def.shape.half_width - r),
                   static_cast<float>(def.shape.half_height - r));
    shape.m_radius = static_cast<float>(r);  // SetAsBox leaves b2_polygonRadius
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.density = 1.0f;  // replaced by SetMassData below
    fd.friction = static_cast<float>(def.friction);
    fd.restitution = static_cast<float>(def.restitution);
    body->CreateFixture(&fd);
    if (def.type == BodyType::dynamic) {
      b2MassData mass;
      mass.mass = static_cast<float>(def.mass);
      mass.center.SetZero();
      // b2MassData::I is about the body origin, which is the centre here
      mass.I = static_cast<float>(box_inertia(def.shape, def.mass));
      body->SetMassData(&mass);
    }
    return body;
  }

  void rebuild() {
    world_ = std::make_unique<b2World>(
        b2Vec2(static_cast<float>(gravity_.x), static_cast<float>(gravity_.y)));
    world_->SetAllowSleeping(false);
    world_->SetContinuousPhysics(settings_.continuous_collision);
    bodies_.clear();
    for (const BodyDef& def : defs_) bodies_.push_back(create(def));
  }

  b2Body* at(BodyId id) const {
    if (id.index >= bodies_.size()) throw RunError("box2d: no body with this id");
    return bodies_[id.index];
  }
  static BodyId id_of(b2Body* body) {
    return BodyId{static_cast<std::uint32_t>(body->GetUserData().pointer)};
  }

  Box2dSettings settings_;
  Capabilities capabilities_;
  Vec2 gravity_{};
  std::vector<BodyDef> defs_;
  std::vector<b2Body*> bodies_;
  std::unique_ptr<b2World> world_;
};

}  // namespace

BackendEntry box2d_backend() {
  BackendEntry e;
  e.name = "box2d";
  e.description = "Box2D 2.4.1: float, sequential impulses, sharp corners (corner_radius 0)";
  const Box2dSettings d;
  e.settings = {
      integer_param("velocity_iterations", d.velocity_iterations, 1, 1000,
                    "velocity constraint iterations per step (Box2D's recommended 8)"),
      integer_param("position_iterations", d.position_iterations, 1, 1000,
                    "position correction iterations per step (Box2D's recommended 3)"),
      bool_param("continuous_collision", d.continuous_collision,
                 "time-of-impact sub-stepping of dynamic-vs-fixed contacts (Box2D's default is "
                 "on; Bullet's box-box and MuJoCo have none; needs corner_radius > 0)"),
      real_param("corner_radius", d.corner_radius, 0.0, 0.05,
                 "skin radius [m] Box2D keeps around each polygon, taken off the box so its faces "
                 "stay put; contact points then sit that far inside the corners (0: sharp, as "
                 "Bullet's and MuJoCo's; Box2D's own is b2_polygonRadius, 0.01)"),
  };
  e.make = [](const ParamSet& values) -> std::unique_ptr<World> {
    initialise_contact_registry_once();
    Box2dSettings s;
    s.velocity_iterations = values.integer("velocity_iterations");
    s.position_iterations = values.integer("position_iterations");
    s.continuous_collision = values.boolean("continuous_collision");
    s.corner_radius = values.real("corner_radius");
    if (s.continuous_collision && !(s.corner_radius > 0.0)) {
      // Box2D's time of impact aims at a separation inside the skin: measured, a 0.1 m box
      // at 100 m/s passes through a 0.1 m wall with sharp polygons (tests/backends)
      throw InputError(
          "box2d.continuous_collision needs box2d.corner_radius > 0 (Box2D's time-of-impact "
          "search misses impacts between sharp polygons); e.g. set both "
          "box2d.continuous_collision=true and box2d.corner_radius=0.01, Box2D's own");
    }
    return std::make_unique<Box2dWorld>(s);
  };
  return e;
}

}  // namespace peglab
