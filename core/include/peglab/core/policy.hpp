#pragma once
// A policy maps (control step, observation) to an action on the actuated body; the
// observation is the task's (Task::observe), by default the actuated body's state. A
// stochastic policy draws its noise from the stream it is given and writes what learners
// need about each step into a per-step record (its layout is the policy's own, documented
// by record_fields()).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "peglab/core/params.hpp"
#include "peglab/core/random.hpp"
#include "peglab/core/task.hpp"
#include "peglab/core/types.hpp"

namespace peglab {

class Policy {
 public:
  virtual ~Policy() = default;
  /// Called before the first act() of each episode (precompute time-only terms here,
  /// so act() stays cheap and allocation-free).
  virtual void begin_episode(const EpisodeSpec& episode) = 0;
  /// The action for control step `step` (0-based) at observation s. Writes record_width()
  /// numbers to record (which is null when record_width() is 0).
  virtual Action act(int step, const State& s, RandomStream& rng, double* record) = 0;
  /// Numbers written per step into the record.
  virtual int record_width() const { return 0; }
  /// Names of the record's columns (size record_width()), for CSV headers.
  virtual std::vector<std::string> record_fields() const { return {}; }
};

struct PolicyEntry {
  std::string name;
  std::string description;  ///< one line
  std::vector<ParamSpec> params;
  std::function<std::unique_ptr<Policy>(const ParamSet&)> make;

  ParamSet default_params() const { return ParamSet("policy '" + name + "'", params); }
};

}  // namespace peglab
