#pragma once
// `peglab robustness EXPERIMENT`: how a policy stands outside pushes. The experiment file's
// [disturbance] table (disturbance.hpp: an impulse or a force pulse, a grid of magnitudes,
// directions uniform or lateral, timing in a window or after the first contact) is applied
// to noise-free rollouts of the file's policy at theta (the file's, or --theta) on every
// engine; per magnitude the success rate with its Wilson 95% interval, and the magnitude
// at which the success rate falls to 50% (linear between the grid's magnitudes). The
// draws are common random numbers: episode j sees the same directions and times at every
// magnitude, on every engine and for every policy, so curves are paired.

#include <optional>
#include <string>
#include <vector>

#include "peglab/core/disturbance.hpp"
#include "peglab/plugin/catalog.hpp"

namespace peglab {

class ExperimentFile;

struct RobustnessArgs {
  std::string experiment;
  std::vector<std::string> backends;  ///< empty: every built backend
  std::vector<double> theta;          ///< empty: the experiment's initial theta
  std::vector<std::string> sets;      ///< "table.key=value" of the file
  std::string out;                    ///< CSV, "" for none
  bool check = false;
};

/// The [disturbance] table of an experiment file (or another table with the same keys,
/// e.g. a suite's [robustness], which also allows other_keys); InputError (file, line,
/// key) on a bad value; nullopt when the file has none.
/// `default_kind` is the kind when the table has no `kind` key.
std::optional<DisturbanceSpec> load_disturbance_spec(
    const ExperimentFile& file, const std::string& table = "disturbance",
    const std::vector<std::string>& other_keys = {}, const std::string& default_kind = "impulse");

/// Magnitude at which the success rate first falls to 0.5, linear between grid points;
/// NaN if it never does within the grid, 0 if it is below 0.5 at the first magnitude.
double half_success_magnitude(const std::vector<double>& magnitudes,
                              const std::vector<double>& rates);

int run_robustness(const Catalog& catalog, const RobustnessArgs& args);

}  // namespace peglab
