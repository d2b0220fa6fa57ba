// Box2D 2.4.1 adapter.
//
// Box2D already gives most of peglab's semantics: forces are cleared after each Step,
// friction combines as sqrt(f1 f2) (b2MixFriction, peglab's rule) and the body angle
// is the unwrapped sweep angle. What the adapter adds:
// - each polygon is shrunk by b2_polygonRadius (0.01 m), the skin Box2D keeps around
//   every polygon, so bodies touch at their defined boxes as on the other engines (the
//   corners are rounded by 0.01 m); without it two touching boxes stay 0.02 m apart;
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

const Capabilities kBox2dCapabilities{
    .reports_penetration = true,
    .exact_reset = true,
    .double_precision = false,
    .contact_skin = 0.0,  // compensated: polygons are shrunk by their skin
    .position_tolerance = 2.0 * b2_linearSlop,
    .min_half_extent = 2.0 * b2_polygonRadius,  // what is left after the skin is taken off
    .contact_model = "sequential impulses, float, polygons shrunk by their 0.01 m skin",
};

struct Box2dSettings {
  int velocity_iterations = 8;
  int position_iterations = 3;
};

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
  explicit Box2dWorld(const Box2dSettings& settings) : settings_(settings) { rebuild(); }

  BodyId add_body(const BodyDef& def) override {
    validate_body_def(def);
    // the shrunk polygon needs some size left (Box2D asserts on a degenerate one)
    if (std::min(def.shape.half_width, def.shape.half_height) <
        kBox2dCapabilities.min_half_extent) {
      throw InputError("box2d: body '" + def.name + "' needs half extents >= " +
                       std::to_string(kBox2dCapabilities.min_half_extent) +
                       " m (Box2D shrinks each polygon by its 0.01 m skin)");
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

  const Capabilities& capabilities() const override { return kBox2dCapabilities; }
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

    // the polygon is shrunk by Box2D's skin (b2_polygonRadius), so that the surface it
    // collides with is the defined box (corners rounded by 0.01 m), as on the other engines
    b2PolygonShape shape;
    shape.SetAsBox(static_cast<float>(def.shape.half_width - b2_polygonRadius),
                   static_cast<float>(def.shape.half_height - b2_polygonRadius));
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
  Vec2 gravity_{};
  std::vector<BodyDef> defs_;
  std::vector<b2Body*> bodies_;
  std::unique_ptr<b2World> world_;
};

}  // namespace

BackendEntry box2d_backend() {
  BackendEntry e;
  e.name = "box2d";
  e.description = "Box2D 2.4.1: float, sequential impulses, polygons shrunk by the 0.01 m skin";
  e.settings = {
      integer_param("velocity_iterations", 8, 1, 1000,
                    "velocity constraint iterations per step (Box2D's recommended 8)"),
      integer_param("position_iterations", 3, 1, 1000,
                    "position correction iterations per step (Box2D's recommended 3)"),
  };
  e.make = [](const ParamSet& values) -> std::unique_ptr<World> {
    initialise_contact_registry_once();
    Box2dSettings s;
    s.velocity_iterations = values.integer("velocity_iterations");
    s.position_iterations = values.integer("position_iterations");
    return std::make_unique<Box2dWorld>(s);
  };
  return e;
}

}  // namespace peglab
