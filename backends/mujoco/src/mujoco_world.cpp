// MuJoCo 2.2.2 adapter.
//
// MuJoCo is a 3-D engine with soft contacts; the adapter makes it a planar world:
// - Model. add_body() only stores the BodyDef. On the first apply_wrench() or step(), an
//   MJCF string is generated from the definitions and compiled through an in-memory
//   mjVFS (nothing is written to disk; about 0.7 ms, 10 ms for the first model of a
//   process). From then on the body list is frozen: add_body() is an InputError (World
//   wants every body before the first step, and recompiling would silently restart the
//   other bodies). Until then pose()/velocity() return the definitions, bit-identical to
//   what the compiled model starts from, and reset() has nothing to do.
// - Bodies. A dynamic body is a <body> at the world origin with three joints, in this
//   order: slide along x, slide along y, hinge about z (no damping, armature, stiffness,
//   limits). Their qpos are the pose itself: x = qpos[slide x], y = qpos[slide y],
//   theta = qpos[hinge] (unwrapped by construction); their qvel are the Twist. The mass
//   matrix is then exactly diag(m, m, I) with I = box_inertia(), given by an explicit
//   <inertial> (inertiafromgeom off; the x and y inertia, set equal to I, act on no
//   degree of freedom), and qfrc_applied of the three dofs is exactly (Fx, Fy, torque).
//   A fixed body is a geom of the world body, placed by pos and quat.
// - Thickness. Every box geom is 2 max(hw, hh) thick in z. The out-of-plane extent has
//   no effect on the motion (there are no z or tilt dofs); making it at least the
//   largest in-plane half extent keeps box-box's separating-axis test from ever
//   choosing the z axis, whose overlap then exceeds any in-plane overlap short of two
//   boxes lying on top of each other.
// - Friction. Default collisions are disabled (contype = conaffinity = 0) and every
//   dynamic-vs-other geom pair is an explicit <pair> whose friction is
//   combined_friction(f1, f2) = sqrt(f1 f2), so MuJoCo's max rule never applies.
//   condim 3 (sliding friction only); condim 1 for a zero coefficient, since MuJoCo
//   would raise a zero friction to 1e-5. One tangent of MuJoCo's contact frame is
//   always in the plane for an in-plane normal, so the pyramidal cone limits planar
//   sliding at exactly mu fn, as the elliptic one does.
// - Restitution. MuJoCo contacts have no restitution coefficient (the bounce follows
//   from solref), so a BodyDef with restitution > 0 is an InputError here.
// - Contact softness. solref (timeconst, dampratio) and solimp (dmin, dmax, width) are
//   set per pair from the settings. The time constant is
//   max(timeconst, timeconst_steps dt), written into every pair whenever the step size
//   changes: a fixed compliance where the step allows it, never below the 2 dt MuJoCo
//   needs (MuJoCo would raise it silently). The default, timeconst 0.00125 s with
//   timeconst_steps 2, is the stiffest contact MuJoCo allows at the peg task's default
//   step (32 substeps), held fixed for finer steps so that refining dt converges to one
//   model (docs/physics-step.md: MuJoCo's success set then settles from 32 substeps on,
//   where with 2 dt at every step it keeps stiffening towards the rigid engines' and
//   converges no faster than they do); coarser steps than 2 dt allows get 2 dt (4
//   substeps: 0.01 s, the seed-like step's old default). timeconst 0 ties the contact to
//   the step throughout. The stiffest allowed contact is the comparable one: on the peg
//   task at dt 5 ms the deepest penetration is 7 mm at 2 dt, 37 mm at 4 dt and 99 mm at
//   0.04 s, against the slot's 50 mm clearance. MuJoCo 2.2.2's
//   box-box gives the solver half the depth of face contacts (the bug fixed in MuJoCo
//   3.3.8; measured: 99.9% of planar box-box contacts), which halves the stiffness and
//   overdamps every contact; with depth_fix (default) the pairs get MuJoCo's "direct"
//   solref with twice the standard stiffness and half the solimp width, so that face
//   contacts follow solref/solimp for their true depth (the rare other contacts are
//   then twice as stiff). Measured with timeconst 0.04 at dt 0.01 (1 kg box, wall):
//   pushed by 1 N it rests 3.3e-6 m inside the wall, by 10 N 3.3e-5 m (linear in F/m);
//   hitting it at 1 m/s it sinks 1.3 cm (contacts are found at the start of a step, so
//   an approach overshoots by up to a step of travel) and rebounds at 6-8% of the speed
//   (dampratio 1: 14%). Soft-contact artefacts seen with every setting tried: a contact
//   sliding at speed is pushed apart (the friction cone feeds back into the normal
//   force), so a box pushed along a wall chatters, off the wall on a third of the steps
//   and by up to 4 mm at dt 0.01 (2.4 mm at 5 ms), with the right friction on average;
//   and static friction creeps, 1.1 mm/s at 2/3 of the friction limit (0.03 mm/s with
//   the elliptic cone and impratio 100).
// - Wrenches. MuJoCo never clears qfrc_applied; the adapter zeroes it after each step.
// - Contacts are those of the last step (MuJoCo detects them before integrating, as Box2D
//   does); none before the first step or after reset(). Box-box yields each planar
//   contact point twice, at +z and -z of the thinner box; the adapter reports the pair
//   as one point (same geoms, same x, y within 1e-6 m), their impulses summed.
//   normal_impulse is the solver's normal force (mj_contactForce) times the step: an
//   estimate of the impulse over the step, exact when the force is constant over it.
//   normal = the contact frame's first row, from body_a to body_b. penetration is the
//   true depth: twice MuJoCo's -dist (see the bug above), capped by the overlap of the
//   two boxes along the normal (which the rare contacts with a correct dist meet).
// - Sizes. <size nconmax njmax> come from max_contacts / max_constraints. Small values
//   keep mj_resetData cheap (it clears njmax^2 doubles: 2.7 us at the defaults, 35 us
//   at MuJoCo's njmax 500); a step that runs out of either is a RunError naming the
//   setting to raise.
// - Divergence. When qpos, qvel or qacc turns NaN or huge, MuJoCo silently resets the
//   data to the model's qpos0; the adapter instead sets every pose and velocity to NaN
//   (until reset()), so that peglab's rollout sees the non-finite state and flags it.
// - Global state. mj_loadXML and MuJoCo's error/warning handlers are process-wide.
//   Compilation runs under one mutex. The adapter installs, once and only if none is
//   set, a warning handler that stays silent (the default prints and appends to
//   MUJOCO_LOG.TXT; the adapter reads the warnings from mjData instead) and an error
//   handler that throws RunError (the default waits for Enter and exits). After such an
//   error the world must be reset().
// - Determinism. reset() is mj_resetData plus the initial qpos/qvel: bit-identical reruns.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <locale>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "peglab/backends/mujoco.hpp"
#include "peglab/core/errors.hpp"

namespace peglab {
namespace {

constexpr const char* kModelFile = "peglab.xml";
constexpr double kTwinTolerance = 1e-6;  // [m] two contact points closer than this are one

const Capabilities kMujocoCapabilities{
    .reports_penetration = true,
    .exact_reset = true,
    .double_precision = true,
    .contact_skin = 0.0,
    .position_tolerance = 1e-4,  // resting sink 3.3e-6 m per N/kg of push: see the top
    .rigid_sliding = false,      // see "Soft-contact artefacts" at the top
    .contact_model =
        "soft contacts (solref/solimp), convex solver, double; explicit pairs "
        "with sqrt(f1 f2) friction; no skin, sinks ~3e-6 m per N/kg",
};

// Timestep compiled into the model; the first step() replaces it (and the solref).
constexpr double kProvisionalDt = 0.01;

struct MujocoSettings {
  // the time constant is max(timeconst, timeconst_steps dt): see "Contact softness"
  double timeconst = 0.00125;
  double timeconst_steps = 2.0;  // MuJoCo's least
  double dampratio = 1.5;
  double solimp_dmin = 0.9;
  double solimp_dmax = 0.95;
  double solimp_width = 0.001;
  bool depth_fix = true;
  int solver = 2;  // mjSOL_NEWTON
  int iterations = 100;
  double tolerance = 1e-8;
  int noslip_iterations = 0;
  int integrator = 0;  // mjINT_EULER
  int cone = 0;        // mjCONE_PYRAMIDAL
  double impratio = 1.0;
  int max_contacts = 32;
  int max_constraints = 128;
};

std::mutex& compile_mutex() {
  static std::mutex mutex;
  return mutex;
}

[[noreturn]] void throw_mujoco_error(const char* message) {
  throw RunError(std::string("mujoco: ") + message);
}

void ignore_mujoco_warning(const char*) {}

void install_handlers_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (mju_user_error == nullptr) mju_user_error = throw_mujoco_error;
    if (mju_user_warning == nullptr) mju_user_warning = ignore_mujoco_warning;
  });
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

/// Where a dynamic body's three joints live in qpos and qvel (x, y, theta order).
struct Dofs {
  std::array<int, 3> qpos{-1, -1, -1};
  std::array<int, 3> qvel{-1, -1, -1};
};

class MujocoWorld final : public World {
 public:
  explicit MujocoWorld(const MujocoSettings& settings) : settings_(settings) {}

  BodyId add_body(const BodyDef& def) override {
    if (model_) {
      throw InputError("mujoco: body '" + def.name +
                       "' added after the first apply_wrench or step, which compiled the "
                       "model; add every body first");
    }
    validate(def);
    defs_.push_back(def);
    return BodyId{static_cast<std::uint32_t>(defs_.size() - 1)};
  }

  void set_gravity(Vec2 gravity) override {
    gravity_ = gravity;
    if (model_) {
      model_->opt.gravity[0] = gravity.x;
      model_->opt.gravity[1] = gravity.y;
      model_->opt.gravity[2] = 0.0;
    }
  }

  void apply_wrench(BodyId id, const Wrench& w) override {
    check(id);
    if (defs_[id.index].type != BodyType::dynamic) return;  // fixed bodies ignore wrenches
    ensure_model();
    const Dofs& dofs = dofs_[id.index];
    mjtNum* f = data_->qfrc_applied;
    f[dofs.qvel[0]] += w.fx;
    f[dofs.qvel[1]] += w.fy;
    f[dofs.qvel[2]] += w.torque;
  }

  void step(double dt) override {
    ensure_model();
    if (failed_) {
      throw RunError("mujoco: an earlier step failed; reset() the world before stepping again");
    }
    if (dt != model_->opt.timestep) set_timestep(dt);
    if (diverged_) return;  // the state stays NaN until reset()
    try {
      mj_step(model_.get(), data_.get());
    } catch (...) {
      failed_ = true;
      throw;
    }
    mju_zero(data_->qfrc_applied, model_->nv);
    check_warnings();
  }

  Pose pose(BodyId id) const override {
    check(id);
    const BodyDef& def = defs_[id.index];
    if (!model_ || def.type != BodyType::dynamic) return def.pose;
    const auto& q = dofs_[id.index].qpos;
    const mjtNum* qpos = data_->qpos;
    return Pose{qpos[q[0]], qpos[q[1]], qpos[q[2]]};
  }

  Twist velocity(BodyId id) const override {
    check(id);
    const BodyDef& def = defs_[id.index];
    if (def.type != BodyType::dynamic) return Twist{};
    if (!model_) return def.velocity;
    const auto& v = dofs_[id.index].qvel;
    const mjtNum* qvel = data_->qvel;
    return Twist{qvel[v[0]], qvel[v[1]], qvel[v[2]]};
  }

  ContactSummary contact_summary() const override {
    ContactSummary summary;
    if (!model_) return summary;
    for (int i = 0; i < data_->ncon; ++i) {
      const mjContact& c = data_->contact[i];
      if (!touching(c)) continue;
      if (owner(i) == i) ++summary.count;
      summary.max_penetration = std::max(summary.max_penetration, penetration(c));
      summary.total_normal_impulse += normal_impulse(i);
    }
    return summary;
  }

  void contacts(std::vector<ContactPoint>& out) const override {
    out.clear();
    if (!model_) return;
    std::vector<int> slot(static_cast<std::size_t>(data_->ncon), -1);  // index into out
    for (int i = 0; i < data_->ncon; ++i) {
      const mjContact& c = data_->contact[i];
      if (!touching(c)) continue;
      int o = owner(i);
      while (o != i && slot[static_cast<std::size_t>(o)] < 0) o = owner(o);  // to its point
      if (o != i) {
        ContactPoint& p = out[static_cast<std::size_t>(slot[static_cast<std::size_t>(o)])];
        p.normal_impulse += normal_impulse(i);
        p.penetration = std::max(p.penetration, penetration(c));
        continue;
      }
      slot[static_cast<std::size_t>(i)] = static_cast<int>(out.size());
      ContactPoint p;
      p.body_a = geom_body_[static_cast<std::size_t>(c.geom1)];
      p.body_b = geom_body_[static_cast<std::size_t>(c.geom2)];
      p.point = Vec2{c.pos[0], c.pos[1]};
      p.normal = Vec2{c.frame[0], c.frame[1]};
      p.normal_impulse = normal_impulse(i);
      p.penetration = penetration(c);
      out.push_back(p);
    }
  }

  void reset() override {
    if (!model_) return;  // nothing has moved yet
    restart();
  }

  const Capabilities& capabilities() const override { return kMujocoCapabilities; }
  std::size_t body_count() const override { return defs_.size(); }

 private:
  static void validate(const BodyDef& def) {
    validate_body_def(def);
    if (def.restitution > 0.0) {
      throw InputError("body '" + def.name +
                       "': the mujoco backend has no restitution (its soft contacts set the "
                       "bounce through mujoco.timeconst and mujoco.dampratio); use restitution 0");
    }
  }

  void check(BodyId id) const {
    if (id.index >= defs_.size()) throw RunError("mujoco: no body with this id");
  }

  /// The contact time constant for physics step dt: the fixed setting where the step
  /// allows it, else timeconst_steps dt (>= 2 dt, MuJoCo's least).
  double timeconst_for(double dt) const {
    return std::max(settings_.timeconst, settings_.timeconst_steps * dt);
  }

  /// solref of every pair for time constant tc (see mjcf() for the depth_fix form).
  void solref_for(double tc, double out[2]) const {
    const double dr = settings_.dampratio;
    if (settings_.depth_fix) {
      out[0] = -2.0 / (tc * tc * dr * dr);
      out[1] = -2.0 / tc;
    } else {
      out[0] = tc;
      out[1] = dr;
    }
  }

  void set_timestep(double dt) {
    if (!(dt > 0.0) || !std::isfinite(dt)) {
      throw InputError("mujoco: step dt must be finite and > 0");
    }
    const double tc = timeconst_for(dt);
    model_->opt.timestep = dt;
    // the contact softness follows the step: rewrite every pair's solref
    double solref[2];
    solref_for(tc, solref);
    for (int i = 0; i < model_->npair; ++i) {
      model_->pair_solref[i * mjNREF] = solref[0];
      model_->pair_solref[i * mjNREF + 1] = solref[1];
    }
  }

  // ---- model generation ---------------------------------------------------------------

  /// MJCF names: "g<i>" for geoms, "b<i>" for bodies, "b<i>x|y|t" for joints. The
  /// BodyDef names (free text) are kept for messages only.
  static std::string mjcf_name(char prefix, std::size_t i, char suffix = '\0') {
    std::string name(1, prefix);  // built by appending: GCC 12 warns on "literal" + string
    name += std::to_string(i);
    if (suffix != '\0') name += suffix;
    return name;
  }
  static std::string geom_name(std::size_t i) { return mjcf_name('g', i); }

  std::string mjcf() const {
    std::ostringstream x;
    x.imbue(std::locale::classic());
    x.precision(17);  // round-trips every double exactly
    mjcf_options(x);
    mjcf_bodies(x);
    mjcf_pairs(x);
    return x.str();
  }

  // the model's compiler, options and sizes, up to <worldbody>
  void mjcf_options(std::ostream& x) const {
    const MujocoSettings& s = settings_;
    static constexpr const char* kSolver[] = {"PGS", "CG", "Newton"};
    static constexpr const char* kIntegrator[] = {"Euler", "RK4", "implicit"};
    static constexpr const char* kCone[] = {"pyramidal", "elliptic"};
    x << "<mujoco model=\"peglab\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      << "  <option timestep=\"" << kProvisionalDt << "\" gravity=\"" << gravity_.x << ' '
      << gravity_.y << " 0\" integrator=\"" << kIntegrator[s.integrator] << "\" cone=\""
      << kCone[s.cone] << "\" impratio=\"" << s.impratio << "\" solver=\"" << kSolver[s.solver]
      << "\" iterations=\"" << s.iterations << "\" tolerance=\"" << s.tolerance
      << "\" noslip_iterations=\"" << s.noslip_iterations << "\"/>\n"
      << "  <size njmax=\"" << s.max_constraints << "\" nconmax=\"" << s.max_contacts << "\"/>\n"
      << "  <worldbody>\n";
  }

  static void box_geom(std::ostream& x, const BodyDef& d) {
    const double hw = d.shape.half_width;
    const double hh = d.shape.half_height;
    x << "type=\"box\" size=\"" << hw << ' ' << hh << ' ' << std::max(hw, hh)
      << "\" contype=\"0\" conaffinity=\"0\"";
  }

  // the fixed bodies as world geoms, each dynamic one a body on slide x, slide y, hinge z
  void mjcf_bodies(std::ostream& x) const {
    for (std::size_t i = 0; i < defs_.size(); ++i) {
      const BodyDef& d = defs_[i];
      if (d.type != BodyType::fixed) continue;
      const double half = 0.5 * d.pose.theta;
      x << "    <geom name=\"" << geom_name(i) << "\" pos=\"" << d.pose.x << ' ' << d.pose.y
        << " 0\" quat=\"" << std::cos(half) << " 0 0 " << std::sin(half) << "\" ";
      box_geom(x, d);
      x << "/>\n";
    }
    for (std::size_t i = 0; i < defs_.size(); ++i) {
      const BodyDef& d = defs_[i];
      if (d.type != BodyType::dynamic) continue;
      const double inertia = box_inertia(d.shape, d.mass);
      const std::string b = mjcf_name('b', i);
      static constexpr const char* kJoint =
          " pos=\"0 0 0\" damping=\"0\" stiffness=\"0\" armature=\"0\" frictionloss=\"0\" "
          "limited=\"false\"/>\n";
      x << "    <body name=\"" << b << "\" pos=\"0 0 0\">\n"
        << "      <joint name=\"" << b << "x\" type=\"slide\" axis=\"1 0 0\"" << kJoint
        << "      <joint name=\"" << b << "y\" type=\"slide\" axis=\"0 1 0\"" << kJoint
        << "      <joint name=\"" << b << "t\" type=\"hinge\" axis=\"0 0 1\"" << kJoint
        << "      <inertial pos=\"0 0 0\" mass=\"" << d.mass << "\" diaginertia=\"" << inertia
        << ' ' << inertia << ' ' << inertia << "\"/>\n"
        << "      <geom name=\"" << geom_name(i) << "\" ";
      box_geom(x, d);
      x << "/>\n"
        << "    </body>\n";
    }
    x << "  </worldbody>\n";
  }

  // every contact pair with its friction and solver parameters
  void mjcf_pairs(std::ostream& x) const {
    const MujocoSettings& s = settings_;
    // solref/solimp of every pair. With depth_fix the stiffness is given directly
    // (solref = -stiffness -damping, MuJoCo's "direct" form) as twice the standard
    // K = 1 / (dmax^2 timeconst^2 dampratio^2) with the standard B = 2 / (dmax timeconst),
    // and the solimp width is halved: box-box face contacts, which MuJoCo 2.2.2 hands to
    // the solver with half their depth, then behave as solref/solimp say for the true
    // depth.
    std::ostringstream sol;
    sol.imbue(std::locale::classic());
    sol.precision(17);
    // the solref written here is provisional: set_timestep() rewrites it from the step
    double solref[2];
    solref_for(timeconst_for(kProvisionalDt), solref);
    sol << "solref=\"" << solref[0] << ' ' << solref[1] << "\" solimp=\"" << s.solimp_dmin << ' '
        << s.solimp_dmax << ' ' << (s.depth_fix ? 0.5 : 1.0) * s.solimp_width << '"';
    const std::string solver_params = sol.str();
    x << "  <contact>\n";
    for (std::size_t i = 0; i < defs_.size(); ++i) {
      if (defs_[i].type != BodyType::dynamic) continue;
      for (std::size_t j = 0; j < defs_.size(); ++j) {
        const bool other_fixed = defs_[j].type == BodyType::fixed;
        if (j == i || (!other_fixed && j < i)) continue;  // each dynamic pair once
        const double mu = combined_friction(defs_[i].friction, defs_[j].friction);
        x << "    <pair geom1=\"" << geom_name(i) << "\" geom2=\"" << geom_name(j) << "\" condim=\""
          << (mu > 0.0 ? 3 : 1) << "\" friction=\"" << mu << ' ' << mu << " 0.005 0.0001 0.0001\" "
          << solver_params << " margin=\"0\" gap=\"0\"/>\n";
      }
    }
    x << "  </contact>\n"
      << "</mujoco>\n";
  }

  void ensure_model() {
    if (!model_) compile();
  }

  void compile() {
    const std::string xml = mjcf();
    std::unique_ptr<mjModel, ModelDeleter> model;
    {
      std::lock_guard<std::mutex> lock(compile_mutex());
      install_handlers_once();
      std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
      mj_defaultVFS(vfs.get());
      if (mj_makeEmptyFileVFS(vfs.get(), kModelFile, static_cast<int>(xml.size())) != 0) {
        throw RunError("mujoco: could not create the in-memory model file");
      }
      const int file = mj_findFileVFS(vfs.get(), kModelFile);
      std::memcpy(vfs->filedata[file], xml.data(), xml.size());
      char error[1000] = "";
      model.reset(mj_loadXML(kModelFile, vfs.get(), error, sizeof error));
      mj_freeLastXML();  // mj_loadXML keeps a global copy of the parsed model
      if (!model) {
        throw RunError(std::string("mujoco: the generated model was refused: ") + error);
      }
    }
    std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
    if (!data) throw RunError("mujoco: could not allocate mjData");

    std::vector<Dofs> dofs(defs_.size());
    std::vector<BodyId> geom_body(static_cast<std::size_t>(model->ngeom));
    for (std::size_t i = 0; i < defs_.size(); ++i) {
      const int g = mj_name2id(model.get(), mjOBJ_GEOM, geom_name(i).c_str());
      if (g < 0) throw RunError("mujoco: generated geom missing from the compiled model");
      geom_body[static_cast<std::size_t>(g)] = BodyId{static_cast<std::uint32_t>(i)};
      if (defs_[i].type != BodyType::dynamic) continue;
      static constexpr const char kSuffix[3] = {'x', 'y', 't'};
      for (int k = 0; k < 3; ++k) {
        const std::string joint = mjcf_name('b', i, kSuffix[k]);
        const int j = mj_name2id(model.get(), mjOBJ_JOINT, joint.c_str());
        if (j < 0) throw RunError("mujoco: generated joint missing from the compiled model");
        dofs[i].qpos[static_cast<std::size_t>(k)] = model->jnt_qposadr[j];
        dofs[i].qvel[static_cast<std::size_t>(k)] = model->jnt_dofadr[j];
      }
    }
    model_ = std::move(model);
    model_->opt.timestep = 0.0;  // unset: the first step() calls set_timestep()
    data_ = std::move(data);
    dofs_ = std::move(dofs);
    geom_body_ = std::move(geom_body);
    restart();
  }

  /// The state right after the bodies were added: bit-identical every time.
  void restart() {
    mjData* d = data_.get();
    mj_resetData(model_.get(), d);  // also clears qfrc_applied, contacts and warnings
    for (std::size_t i = 0; i < defs_.size(); ++i) {
      const BodyDef& def = defs_[i];
      if (def.type != BodyType::dynamic) continue;
      const Dofs& dofs = dofs_[i];
      d->qpos[dofs.qpos[0]] = def.pose.x;
      d->qpos[dofs.qpos[1]] = def.pose.y;
      d->qpos[dofs.qpos[2]] = def.pose.theta;
      d->qvel[dofs.qvel[0]] = def.velocity.vx;
      d->qvel[dofs.qvel[1]] = def.velocity.vy;
      d->qvel[dofs.qvel[2]] = def.velocity.omega;
    }
    diverged_ = false;
    failed_ = false;
  }

  void check_warnings() {
    mjWarningStat* w = data_->warning;
    if (w[mjWARN_BADQPOS].number > 0 || w[mjWARN_BADQVEL].number > 0 ||
        w[mjWARN_BADQACC].number > 0) {
      // MuJoCo has already reset the data to qpos0; make the divergence visible instead
      const mjtNum nan = std::numeric_limits<mjtNum>::quiet_NaN();
      for (int i = 0; i < model_->nq; ++i) data_->qpos[i] = nan;
      for (int i = 0; i < model_->nv; ++i) data_->qvel[i] = nan;
      data_->ncon = 0;
      diverged_ = true;
    }
    const bool contacts_full = w[mjWARN_CONTACTFULL].number > 0;
    const bool constraints_full = w[mjWARN_CNSTRFULL].number > 0;
    w[mjWARN_CONTACTFULL].number = 0;
    w[mjWARN_CNSTRFULL].number = 0;
    if (contacts_full) {
      throw RunError(
          "mujoco: more than mujoco.max_contacts = " + std::to_string(settings_.max_contacts) +
          " contacts in one step; raise the setting mujoco.max_contacts");
    }
    if (constraints_full) {
      throw RunError("mujoco: more than mujoco.max_constraints = " +
                     std::to_string(settings_.max_constraints) +
                     " constraint rows in one step (4 per contact with the pyramidal cone, 3 "
                     "with the elliptic one); raise the setting mujoco.max_constraints");
    }
  }

  // ---- contacts -------------------------------------------------------------------------

  static bool touching(const mjContact& c) { return c.dist <= 0.0; }

  /// The first touching contact that is the same planar point as contact i (i itself if
  /// none): box-box reports each planar point at +z and -z.
  int owner(int i) const {
    const mjContact& c = data_->contact[i];
    for (int j = 0; j < i; ++j) {
      const mjContact& o = data_->contact[j];
      if (touching(o) && o.geom1 == c.geom1 && o.geom2 == c.geom2 &&
          std::abs(o.pos[0] - c.pos[0]) <= kTwinTolerance &&
          std::abs(o.pos[1] - c.pos[1]) <= kTwinTolerance) {
        return j;
      }
    }
    return i;
  }

  /// True depth [m] of a contact: twice -dist, since MuJoCo 2.2.2's box-box reports
  /// half the depth of face contacts (fixed in MuJoCo 3.3.8), capped by the overlap of
  /// the two boxes along the normal, from the geom poses the contact was found at (for a
  /// vertex on a face that overlap is the vertex's depth, as Box2D reports it).
  double penetration(const mjContact& c) const {
    const mjtNum* n = c.frame;  // from geom1 to geom2
    double overlap = 0.0;
    for (const int g : {c.geom1, c.geom2}) {
      const mjtNum* r = data_->geom_xmat + 9 * g;  // columns are the box axes
      const mjtNum* size = model_->geom_size + 3 * g;
      for (int k = 0; k < 3; ++k) {
        overlap += std::abs(n[0] * r[k] + n[1] * r[3 + k] + n[2] * r[6 + k]) * size[k];
      }
    }
    const mjtNum* p1 = data_->geom_xpos + 3 * c.geom1;
    const mjtNum* p2 = data_->geom_xpos + 3 * c.geom2;
    overlap -= (p2[0] - p1[0]) * n[0] + (p2[1] - p1[1]) * n[1] + (p2[2] - p1[2]) * n[2];
    return std::max(0.0, std::min(-2.0 * c.dist, overlap));
  }

  double normal_impulse(int i) const {
    mjtNum force[6];
    mj_contactForce(model_.get(), data_.get(), i, force);
    return force[0] * model_->opt.timestep;
  }

  MujocoSettings settings_;
  Vec2 gravity_{};
  std::vector<BodyDef> defs_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  std::vector<Dofs> dofs_;         // per BodyId; unused for fixed bodies
  std::vector<BodyId> geom_body_;  // per MuJoCo geom id
  bool diverged_ = false;          // state is NaN until reset()
  bool failed_ = false;            // a MuJoCo error interrupted a step
};

}  // namespace

BackendEntry mujoco_backend() {
  BackendEntry e;
  e.name = "mujoco";
  e.description = "MuJoCo 2.2.2: double, soft contacts, slide-x/slide-y/hinge-z joints";
  const MujocoSettings d;
  e.settings = {
      real_param("timeconst", d.timeconst, 0.0, 10.0,
                 "contact solref[0]: the soft-contact time constant is max(timeconst, "
                 "timeconst_steps x dt) [s]: fixed where the step allows, so refining dt "
                 "converges to one model (0.00125 = 2 dt at the peg task's default step); 0: "
                 "tied to the step, a model that stiffens towards rigid as dt -> 0"),
      real_param("timeconst_steps", d.timeconst_steps, 2.0, 1000.0,
                 "least time constant in physics steps [1] (2, the stiffest MuJoCo allows)"),
      real_param("dampratio", d.dampratio, 0.01, 100.0,
                 "contact solref[1]: damping ratio (1 = critical); 1.5 rebounds 6-8% of an "
                 "impact speed (1: 12-15%), sink grows with its square"),
      real_param("solimp_dmin", 0.9, 1e-4, 0.9999,
                 "contact solimp[0]: impedance at zero penetration (MuJoCo's default)"),
      real_param("solimp_dmax", 0.95, 1e-4, 0.9999,
                 "contact solimp[1]: impedance at penetration >= solimp_width (MuJoCo's default)"),
      real_param("solimp_width", 0.001, 1e-9, 10.0,
                 "contact solimp[2]: penetration over which impedance goes dmin -> dmax [m]"),
      bool_param("depth_fix", true,
                 "compensate MuJoCo 2.2.2's box-box bug (face contacts reach the solver with half "
                 "their depth); false gives the engine's own behaviour"),
      integer_param("solver", 2, 0, 2,
                    "constraint solver: 0 PGS, 1 CG, 2 Newton (MuJoCo's default)"),
      integer_param("iterations", 100, 1, 100000,
                    "maximum solver iterations per step (MuJoCo's default)"),
      real_param("tolerance", 1e-8, 0.0, 1.0,
                 "solver early-termination tolerance (MuJoCo's default; 0 runs every iteration)"),
      integer_param("noslip_iterations", 0, 0, 10000,
                    "noslip post-solver iterations (MuJoCo's default 0)"),
      integer_param("integrator", 0, 0, 2,
                    "0 Euler (semi-implicit: velocity first, then position), 1 RK4, "
                    "2 implicit in velocity"),
      integer_param("cone", 0, 0, 1, "friction cone: 0 pyramidal (MuJoCo's default), 1 elliptic"),
      real_param("impratio", 1.0, 1e-4, 1e4,
                 "elliptic cone only: friction-to-normal impedance ratio; > 1 (e.g. 100) stops "
                 "the slow creep of static friction"),
      // upper bounds: MuJoCo 2.2's dense constraint matrices take njmax^2 memory (measured:
      // 2000 rows 57 MB, 5000 300 MB, 10000 1.2 GB and a 6 s reset; 20000 fails to allocate)
      integer_param("max_contacts", 32, 1, 10000,
                    "contact list size (MJCF nconmax); a step with more contacts is an error"),
      integer_param("max_constraints", 128, 1, 5000,
                    "constraint rows (MJCF njmax; 4 per contact pyramidal, 3 elliptic); "
                    "memory and reset cost grow with its square"),
  };
  e.make = [](const ParamSet& values) -> std::unique_ptr<World> {
    MujocoSettings s;
    s.timeconst = values.real("timeconst");
    s.timeconst_steps = values.real("timeconst_steps");
    s.dampratio = values.real("dampratio");
    s.solimp_dmin = values.real("solimp_dmin");
    s.solimp_dmax = values.real("solimp_dmax");
    s.solimp_width = values.real("solimp_width");
    s.depth_fix = values.boolean("depth_fix");
    s.solver = values.integer("solver");
    s.iterations = values.integer("iterations");
    s.tolerance = values.real("tolerance");
    s.noslip_iterations = values.integer("noslip_iterations");
    s.integrator = values.integer("integrator");
    s.cone = values.integer("cone");
    s.impratio = values.real("impratio");
    s.max_contacts = values.integer("max_contacts");
    s.max_constraints = values.integer("max_constraints");
    return std::make_unique<MujocoWorld>(s);
  };
  return e;
}

}  // namespace peglab
