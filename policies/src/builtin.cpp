#include "peglab/policies/builtin.hpp"

#include <fmt/format.h>

#include "peglab/core/errors.hpp"
#include "peglab/policies/dmp.hpp"
#include "peglab/policies/learnable.hpp"
#include "peglab/policies/linear_gaussian.hpp"

namespace peglab {

DmpConfig dmp_config_from(const ParamSet& p) {
  DmpConfig c;
  c.stiffness = p.real("stiffness");
  c.damping = p.real("damping");
  c.centres = {p.real("centre")};
  c.widths = {p.real("width")};
  c.final_phase = p.real("final_phase");
  c.weights = {std::vector<double>{p.real("theta_x")}, std::vector<double>{p.real("theta_y")},
               std::vector<double>{p.real("theta_theta")}};
  // p > 1: spread in time; every basis starts at theta_d, so (the normalised activations
  // summing to 1) the initial forcing is the one-basis forcing of weight theta_d
  if (p.integer("basis_count") > 1) spread_bases(c, static_cast<int>(p.integer("basis_count")));
  // bases given as lists replace both
  const std::vector<double>& centres = p.reals("centres");
  const std::vector<double>& widths = p.reals("widths");
  if (!centres.empty() || !widths.empty()) {
    if (centres.empty() || widths.empty()) {
      throw ParamError(centres.empty() ? "widths" : "centres",
                       "'centres' and 'widths' go together: give both, one number per basis");
    }
    if (widths.size() != centres.size()) {
      throw ParamError("widths", fmt::format("'widths' has {} numbers and 'centres' {}; one of "
                                             "each per basis",
                                             widths.size(), centres.size()));
    }
    if (p.is_set("basis_count") &&
        static_cast<std::size_t>(p.integer("basis_count")) != centres.size()) {
      throw ParamError("basis_count", fmt::format("'basis_count' = {} but 'centres' has {} numbers",
                                                  p.integer("basis_count"), centres.size()));
    }
    set_bases(c, centres, widths);
  }
  c.exploration = static_cast<Exploration>(p.integer("exploration"));
  c.variance = p.real("variance");
  return c;
}

void register_builtin_policies(Registry<PolicyEntry>& registry) {
  PolicyEntry pd;
  pd.name = "pd";
  pd.description =
      "PD controller a = -K (s - g) - D v on x, y and theta (seed eq. 4 without forcing)";
  pd.params = {
      real_param("stiffness", 1.0, 0.0, 1e6, "K, spring gain [N/m, N m/rad]"),
      real_param("damping", 0.5, 0.0, 1e6, "D, damping gain [N s/m, N m s/rad]"),
  };
  pd.make = [](const ParamSet& p) -> std::unique_ptr<Policy> {
    return std::make_unique<PdPolicy>(p.real("stiffness"), p.real("damping"));
  };
  registry.add(std::move(pd));

  PolicyEntry dmp;
  dmp.name = "dmp";
  dmp.description =
      "DMP with p RBF bases per DOF (seed eq. 4-7; the seed's p = 1); theta_* are forcing weights";
  dmp.params = {
      real_param("stiffness", 1.0, 0.0, 1e6, "K, spring gain [N/m, N m/rad]"),
      real_param("damping", 0.5, 0.0, 1e6, "D, damping gain [N s/m, N m s/rad]"),
      integer_param("basis_count", 1, 1, 100,
                    "p basis functions per DOF; p > 1 spreads them evenly in time "
                    "(spread_bases), and an experiment file may give centres/widths arrays"),
      real_param("centre", 0.95, 0.0, 1.0, "c_0, phase at which the basis peaks (p = 1)"),
      real_param("width", 2.0, 1e-6, 1e6, "h_0, basis width (p = 1)"),
      real_param("final_phase", 0.01, 1e-9, 0.999, "canonical phase z at the horizon"),
      real_param("theta_x", 0.0, -1e6, 1e6, "forcing weight on x [N/m]"),
      real_param("theta_y", 0.0, -1e6, 1e6, "forcing weight on y [N/m]"),
      real_param("theta_theta", 0.0, -1e6, 1e6, "forcing weight on theta [N m/rad]"),
      integer_param("exploration", 0, 0, 2,
                    "0 none, 1 parameter space (eq. 8), 2 action space (eq. 13); chosen by the "
                    "learner when learning"),
      real_param("variance", 0.001, 0.0, 1e6, "exploration noise variance Sigma (per DOF)"),
      reals_param("centres", {}, 0.0, 1.0, 0, 100,
                  "c_j, one phase per basis function (with widths; replaces centre, width and "
                  "basis_count's spread)"),
      reals_param("widths", {}, 1e-6, 1e6, 0, 100, "h_j, one width per basis function"),
      texts_param("learned_dofs", {"y", "theta"}, {"x", "y", "theta"}, 1, 3,
                  "the DOFs whose forcing weights a learning run learns (theta), in this order"),
  };
  dmp.make = [](const ParamSet& p) -> std::unique_ptr<Policy> {
    return std::make_unique<DmpPolicy>(dmp_config_from(p));
  };
  dmp.learnable = dmp_learnable();
  registry.add(std::move(dmp));
  PolicyEntry linear = linear_gaussian_policy_entry();
  linear.learnable = linear_gaussian_learnable();
  registry.add(std::move(linear));
}

}  // namespace peglab
