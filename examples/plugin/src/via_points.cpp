#include "via_points.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "peglab/core/errors.hpp"
#include "peglab/core/rollout.hpp"

namespace peglab_example {
namespace {

using namespace peglab;

struct ViaConfig {
  double stiffness = 1.0, damping = 0.5, reach = 0.5, variance = 0.0;
  double final_cost = 0.0;  // W, the weight of ||s_T - g||^2 in the learning cost
  int points = 2;
  std::vector<int> dofs;  // the learned DOFs' indices in the pose
};

ViaConfig config_from(const ParamSet& p) {
  ViaConfig c;
  c.stiffness = p.real("stiffness");
  c.damping = p.real("damping");
  c.reach = p.real("reach");
  c.variance = p.real("variance");
  c.points = p.integer("points");
  for (const std::string& d : p.texts("dofs")) {
    const int i = d == "x" ? 0 : d == "y" ? 1 : 2;
    if (std::find(c.dofs.begin(), c.dofs.end(), i) != c.dofs.end()) {
      throw ParamError("dofs", "DOF '" + d + "' is listed twice in 'dofs'");
    }
    c.dofs.push_back(i);
  }
  return c;
}

// The straight line from s0 to g: via point j of n on DOF d
double on_line(const State& s0, const State& g, int d, int j, int n) {
  return s0[d] + (g[d] - s0[d]) * static_cast<double>(j) / (n + 1);
}

class ViaPoints final : public SampledPolicy {
 public:
  // theta: the learned via points (DOF-major); empty: every via point on the line
  ViaPoints(ViaConfig c, Eigen::VectorXd theta, bool explore)
      : c_(std::move(c)), theta_(std::move(theta)), explore_(explore && c_.variance > 0.0) {}

  void begin_episode(const EpisodeSpec& ep) override {
    const int n = c_.points;
    const int steps = ep.horizon;
    const double span = std::max(1.0, c_.reach * steps) / (n + 1);  // between knots
    // the via points: the line, and theta where it is learned
    std::vector<State> q(static_cast<std::size_t>(n) + 2, ep.initial_state);
    q.back() = ep.goal;
    for (int j = 1; j <= n; ++j) {
      for (int d = 0; d < kDofCount; ++d) q[j][d] = on_line(ep.initial_state, ep.goal, d, j, n);
    }
    for (std::size_t i = 0; i < c_.dofs.size() && theta_.size() > 0; ++i) {
      for (int j = 1; j <= n; ++j)
        q[j][c_.dofs[i]] = theta_[static_cast<Eigen::Index>(i) * n + j - 1];
    }
    reference_.assign(static_cast<std::size_t>(steps), ep.goal);
    weights_.assign(static_cast<std::size_t>(steps) * n, 0.0);
    for (int t = 0; t < steps; ++t) {
      const double u = t / span;  // knot coordinate: knot j at u = j
      if (u >= n + 1) continue;   // past the last knot: the goal, no via point's weight
      const int j = static_cast<int>(u);
      const double f = u - j;
      reference_[t] = (1.0 - f) * q[j] + f * q[j + 1];
      if (j >= 1) weights_[static_cast<std::size_t>(t) * n + j - 1] = 1.0 - f;
      if (j + 1 <= n) weights_[static_cast<std::size_t>(t) * n + j] = f;
    }
  }

  Action act(int step, const State& s, RandomStream& rng, double* record) override {
    const State& r =
        reference_[static_cast<std::size_t>(std::min<int>(step, reference_.size() - 1))];
    Action a;
    for (int d = 0; d < kDofCount; ++d)
      a[d] = -c_.stiffness * (s[d] - r[d]) - c_.damping * s[d + 3];
    if (!explore_) return a;
    const double sigma = std::sqrt(c_.variance);
    for (int d = 0; d < kDofCount; ++d) record[d] = 0.0;
    for (const int d : c_.dofs) {
      record[d] = sigma * rng.normal();
      a[d] += record[d];
    }
    return a;
  }

  int record_width() const override { return explore_ ? kDofCount : 0; }
  std::vector<std::string> record_fields() const override {
    if (!explore_) return {};
    return {"eps_x", "eps_y", "eps_theta"};
  }

  // cost eq. 2-3 (or the task's state costs); the score of the action noise:
  // d mu_d / d q_{j,d} = K w_j(t), so score_{j,d} = sum_t K w_j(t) eps_{t,d} / sigma^2
  RolloutSample sample(const Trajectory& rollout, const Task& task) const override {
    RolloutSample out;
    const auto declared = declared_state_costs(task, rollout);
    const State& goal = task.episode().goal;
    out.cost = declared ? declared->sum() : squared_distance_cost(rollout, goal);
    out.cost += c_.final_cost * (rollout.final_state() - goal).squaredNorm();
    out.diverged = rollout.diverged;
    if (!explore_) return out;
    const int n = c_.points;
    out.score = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(c_.dofs.size()) * n);
    for (int t = 0; t < rollout.steps; ++t) {
      const double* eps = rollout.record(t);
      for (std::size_t i = 0; i < c_.dofs.size(); ++i) {
        for (int j = 0; j < n; ++j) {
          out.score[static_cast<Eigen::Index>(i) * n + j] +=
              c_.stiffness * weights_[static_cast<std::size_t>(t) * n + j] * eps[c_.dofs[i]] /
              c_.variance;
        }
      }
    }
    return out;
  }

 private:
  ViaConfig c_;
  Eigen::VectorXd theta_;
  bool explore_;
  std::vector<State> reference_;  // r(t), t = 0..T-1
  std::vector<double> weights_;   // T x n: w_j(t) of the via points
};

class ViaLearnable final : public LearnablePolicy {
 public:
  ViaLearnable(ViaConfig c, const EpisodeSpec& ep, SampleNeeds needs)
      : c_(std::move(c)), explore_(needs == SampleNeeds::score) {
    initial_.resize(static_cast<Eigen::Index>(c_.dofs.size()) * c_.points);
    for (std::size_t i = 0; i < c_.dofs.size(); ++i) {
      for (int j = 1; j <= c_.points; ++j) {
        initial_[static_cast<Eigen::Index>(i) * c_.points + j - 1] =
            on_line(ep.initial_state, ep.goal, c_.dofs[i], j, c_.points);
      }
    }
  }
  Eigen::VectorXd initial() const override { return initial_; }
  std::vector<std::string> parameter_names() const override {
    static const char* names[] = {"x", "y", "theta"};
    std::vector<std::string> out;
    for (const int d : c_.dofs) {
      for (int j = 1; j <= c_.points; ++j) {
        std::string name = "q";  // appended: g++ 12 -O3 warns (-Wrestrict) on "q" + ...
        name += std::to_string(j);
        name += '_';
        name += names[d];
        out.push_back(std::move(name));
      }
    }
    return out;
  }
  std::unique_ptr<SampledPolicy> make(const Eigen::VectorXd& theta,
                                      bool noise_free) const override {
    if (theta.size() != initial_.size() || !theta.allFinite()) {
      throw InputError("via_points: expected " + std::to_string(initial_.size()) +
                       " finite via-point coordinates");
    }
    return std::make_unique<ViaPoints>(c_, theta, explore_ && !noise_free);
  }

 private:
  ViaConfig c_;
  bool explore_;
  Eigen::VectorXd initial_;
};

}  // namespace

PolicyEntry via_points_policy() {
  PolicyEntry e;
  e.name = "via_points";
  e.description =
      "a PD tracking a reference through via points from the start to the goal; theta: the via "
      "points (example plugin)";
  e.params = {real_param("stiffness", 1.0, 0.0, 1e6, "K [N/m, N m/rad]"),
              real_param("damping", 0.5, 0.0, 1e6, "D [N s/m, N m s/rad]"),
              integer_param("points", 2, 1, 8, "via points between the start and the goal"),
              real_param("reach", 0.5, 0.05, 1.0, "fraction of the horizon the goal is reached at"),
              real_param("variance", 0.1, 0.0, 1e6,
                         "action noise sigma^2 on the learned DOFs, for learners that need a "
                         "score [N^2]"),
              texts_param("dofs", {"y", "theta"}, {"x", "y", "theta"}, 1, 3,
                          "the DOFs whose via points are learned")};
  e.make = [](const ParamSet& p) -> std::unique_ptr<Policy> {
    return std::make_unique<ViaPoints>(config_from(p), Eigen::VectorXd(), false);
  };
  e.learnable.serves = {SampleNeeds::cost, SampleNeeds::score};
  e.learnable.cost_params = {
      real_param("final_cost", 0.0, 0.0, 1e9, "W, the weight of ||s_T - g||^2 added to the cost")};
  e.learnable.make = [](const LearnableSetup& s) -> std::unique_ptr<LearnablePolicy> {
    ViaConfig c = config_from(s.policy);
    c.final_cost = s.cost.real("final_cost");
    return std::make_unique<ViaLearnable>(std::move(c), s.task.episode(), s.needs);
  };
  return e;
}

}  // namespace peglab_example
