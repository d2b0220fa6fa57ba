// The raw MuJoCo loop: what the mujoco adapter (backends/mujoco/src/mujoco_world.cpp) and
// RolloutRunner do for the peg scene, with nothing in between. The same MJCF (walls and
// floor as world geoms, the peg as a body with slide-x, slide-y, hinge-z joints and an
// explicit inertial; 2 max(hw, hh) thick boxes; default collisions off and one <pair> per
// peg-vs-fixed geom with friction sqrt(f1 f2), condim 3; Newton, 100 iterations, tolerance
// 1e-8, Euler, pyramidal cone; njmax 128, nconmax 32), loaded through an in-memory mjVFS;
// then, as the adapter's first step does, the timestep dt and every pair's solref set to
// the "direct" (-2 / (tc^2 dr^2), -2 / tc) with tc = max(0.00125 s, 2 dt), dr = 1.5 (its
// depth_fix; solimp width halved in the MJCF). Per episode mj_resetData and the initial
// qpos; the PD wrench (K = 1, D = 0.5 towards (0, -9, -pi/2)) is computed once per control
// step and written to qfrc_applied, which holds over the control step's mj_step calls.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <locale>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "peglab/bench/raw_mujoco.hpp"

namespace peglab::bench {
namespace {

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
constexpr double kDampratio = 1.5, kSolimpDmin = 0.9, kSolimpDmax = 0.95, kSolimpWidth = 0.001;
constexpr double kProvisionalDt = 0.01;
constexpr double kTimeconst = 0.00125;  // the adapter's default fixed time constant [s]
double timeconst_for(double dt) { return std::max(kTimeconst, 2.0 * dt); }
constexpr const char* kModelFile = "raw_peg.xml";

void solref_for(double tc, double out[2]) {
  out[0] = -2.0 / (tc * tc * kDampratio * kDampratio);
  out[1] = -2.0 / tc;
}

std::string peg_mjcf() {
  std::ostringstream x;
  x.imbue(std::locale::classic());
  x.precision(17);
  x << "<mujoco model=\"peglab\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option timestep=\"" << kProvisionalDt
    << "\" gravity=\"0 0 0\" integrator=\"Euler\" cone=\"pyramidal\" impratio=\"1\" "
       "solver=\"Newton\" iterations=\"100\" tolerance=\"1e-08\" noslip_iterations=\"0\"/>\n"
    << "  <size njmax=\"128\" nconmax=\"32\"/>\n"
    << "  <worldbody>\n";
  auto box = [&x](double hw, double hh) {
    x << "type=\"box\" size=\"" << hw << ' ' << hh << ' ' << std::max(hw, hh)
      << "\" contype=\"0\" conaffinity=\"0\"";
  };
  const double half_slot = 0.5 * kSlotWidth;
  int g = 0;
  for (double side : {-1.0, 1.0}) {
    x << "    <geom name=\"g" << g++ << "\" pos=\"" << side * (half_slot + 0.5 * kWallWidth) << ' '
      << kSlotFloorY + 0.5 * kSlotDepth << " 0\" quat=\"1 0 0 0\" ";
    box(0.5 * kWallWidth, 0.5 * kSlotDepth);
    x << "/>\n";
  }
  x << "    <geom name=\"g" << g++ << "\" pos=\"0 " << kSlotFloorY - 0.5
    << " 0\" quat=\"1 0 0 0\" ";
  box(half_slot + kWallWidth, 0.5);
  x << "/>\n";
  const double w = kPegLength, h = kPegWidth;
  const double inertia = kPegMass * (w * w + h * h) / 12.0;
  constexpr const char* kJoint =
      " pos=\"0 0 0\" damping=\"0\" stiffness=\"0\" armature=\"0\" frictionloss=\"0\" "
      "limited=\"false\"/>\n";
  x << "    <body name=\"peg\" pos=\"0 0 0\">\n"
    << "      <joint name=\"px\" type=\"slide\" axis=\"1 0 0\"" << kJoint
    << "      <joint name=\"py\" type=\"slide\" axis=\"0 1 0\"" << kJoint
    << "      <joint name=\"pt\" type=\"hinge\" axis=\"0 0 1\"" << kJoint
    << "      <inertial pos=\"0 0 0\" mass=\"" << kPegMass << "\" diaginertia=\"" << inertia << ' '
    << inertia << ' ' << inertia << "\"/>\n"
    << "      <geom name=\"g3\" ";
  box(0.5 * kPegLength, 0.5 * kPegWidth);
  x << "/>\n"
    << "    </body>\n"
    << "  </worldbody>\n"
    << "  <contact>\n";
  double solref[2];
  solref_for(timeconst_for(kProvisionalDt), solref);
  const double mu = std::sqrt(kFriction * kFriction);
  for (int other = 0; other < 3; ++other) {
    x << "    <pair geom1=\"g3\" geom2=\"g" << other << "\" condim=\"3\" friction=\"" << mu << ' '
      << mu << " 0.005 0.0001 0.0001\" solref=\"" << solref[0] << ' ' << solref[1] << "\" solimp=\""
      << kSolimpDmin << ' ' << kSolimpDmax << ' ' << 0.5 * kSolimpWidth
      << "\" margin=\"0\" gap=\"0\"/>\n";
  }
  x << "  </contact>\n"
    << "</mujoco>\n";
  return x.str();
}

}  // namespace

struct RawPegMujoco::Impl {
  explicit Impl(int substeps_) : substeps(substeps_) {
    const std::string xml = peg_mjcf();
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    if (mj_makeEmptyFileVFS(vfs.get(), kModelFile, static_cast<int>(xml.size())) != 0) {
      throw std::runtime_error("raw mujoco: could not create the in-memory model file");
    }
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), kModelFile)], xml.data(), xml.size());
    char error[1000] = "";
    model = mj_loadXML(kModelFile, vfs.get(), error, sizeof error);
    mj_freeLastXML();
    mj_deleteVFS(vfs.get());
    if (model == nullptr) throw std::runtime_error(std::string("raw mujoco: ") + error);
    data = mj_makeData(model);
    const double dt = kControlPeriod / substeps;
    model->opt.timestep = dt;
    double solref[2];
    solref_for(timeconst_for(dt), solref);
    for (int i = 0; i < model->npair; ++i) {
      model->pair_solref[i * mjNREF] = solref[0];
      model->pair_solref[i * mjNREF + 1] = solref[1];
    }
    const char* joints[3] = {"px", "py", "pt"};
    for (int k = 0; k < 3; ++k) {
      const int j = mj_name2id(model, mjOBJ_JOINT, joints[k]);
      qpos[k] = model->jnt_qposadr[j];
      qvel[k] = model->jnt_dofadr[j];
    }
  }
  ~Impl() {
    mj_deleteData(data);
    mj_deleteModel(model);
  }

  void episode(double* final_state) {
    mj_resetData(model, data);
    data->qpos[qpos[0]] = kStartX;
    data->qpos[qpos[1]] = kStartY;
    data->qpos[qpos[2]] = kStartTheta;
    double s[6] = {};
    auto observe = [&] {
      for (int k = 0; k < 3; ++k) {
        s[k] = data->qpos[qpos[k]];
        s[k + 3] = data->qvel[qvel[k]];
      }
    };
    for (int t = 0; t < kHorizon; ++t) {
      observe();
      for (int d = 0; d < 3; ++d) {
        // MuJoCo never clears qfrc_applied: it holds for the control step's steps
        data->qfrc_applied[qvel[d]] = -kStiffness * (s[d] - kGoal[d]) - kDamping * s[d + 3];
      }
      for (int k = 0; k < substeps; ++k) mj_step(model, data);
    }
    if (final_state != nullptr) {
      observe();
      for (int i = 0; i < 6; ++i) final_state[i] = s[i];
    }
  }

  int substeps = 32;
  mjModel* model = nullptr;
  mjData* data = nullptr;
  int qpos[3] = {};
  int qvel[3] = {};
};

RawPegMujoco::RawPegMujoco(int substeps) : impl_(std::make_unique<Impl>(substeps)) {}
RawPegMujoco::~RawPegMujoco() = default;

double RawPegMujoco::run(int episodes, double* final_state) {
  const auto start = std::chrono::steady_clock::now();
  for (int e = 0; e < episodes; ++e) impl_->episode(e + 1 == episodes ? final_state : nullptr);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace peglab::bench
