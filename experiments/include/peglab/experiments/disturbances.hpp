#pragma once
// Disturbances as an experiment describes them: a [disturbance] table (or a suite's
// [robustness] / [stability]: peglab/core/disturbance.hpp's impulses, force pulses and
// execution noise, a grid of magnitudes, directions uniform or lateral, timing in a window
// or after the first contact), and one magnitude's episodes counted. The draws are common
// random numbers: episode j sees the same directions and times at every magnitude, on every
// engine and for every policy, so curves are paired. Used by `peglab robustness` and the
// suite's disturbance studies.

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "peglab/core/disturbance.hpp"

namespace peglab {

class ExperimentFile;

/// The [disturbance] table of an experiment file (or another table with the same keys,
/// e.g. a suite's [robustness], which also allows other_keys); InputError (file, line,
/// key) on a bad value; nullopt when the file has none.
/// `default_kind` is the kind when the table has no `kind` key.
std::optional<DisturbanceSpec> load_disturbance_spec(
    const ExperimentFile& file, const std::string& table = "disturbance",
    const std::vector<std::string>& other_keys = {}, const std::string& default_kind = "impulse");

/// What a spec's disturbances are, in one sentence (the command's header, a report's text).
std::string describe_disturbances(const DisturbanceSpec& spec);

/// Episodes of the policy at theta under spec's draws at one magnitude (episode j sees the
/// draws of sample j: common random numbers): how many succeeded and how many diverged.
/// `stop` (may be null) ends the count early; then `stopped` is set.
struct DisturbedCount {
  int successes = 0;
  int diverged = 0;
  bool stopped = false;
};
class ProblemRollouts;
DisturbedCount count_disturbed(ProblemRollouts& rollouts, const DisturbanceSpec& spec,
                               double magnitude, const Eigen::VectorXd& theta, std::uint64_t seed,
                               const std::atomic<bool>* stop = nullptr);

}  // namespace peglab
