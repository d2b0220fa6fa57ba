#pragma once
// A suite over several processes (distributed_suite.cpp): the coordinator's side, used by
// run_suite on rank 0, and a worker's whole life on every other rank.

#include <chrono>
#include <string>
#include <vector>

#include "peglab/study/messenger.hpp"
#include "peglab/study/suite.hpp"
#include "suite_spec.hpp"

namespace peglab::suite_detail {

class Coordinator {
 public:
  explicit Coordinator(Messenger& messenger);
  /// Stops every worker (release) if the run ended without it, e.g. on an error.
  ~Coordinator();
  Coordinator(const Coordinator&) = delete;
  Coordinator& operator=(const Coordinator&) = delete;

  /// Waits for every worker's hello; InputError if a worker could not load the suite or
  /// has other inputs (digest) than rank 0.
  void start(const std::string& digest);
  /// Runs units on the workers, largest expected cost first, committing each result as it
  /// arrives; false if stopped (Ctrl-C), RunError if a unit failed on a worker.
  bool run(std::vector<PlannedUnit>& units, ResultStore& store, const std::string& phase,
           long& done, long total, std::chrono::steady_clock::time_point start);
  /// Sends every worker the store, from which it plans phase 2 as rank 0 did.
  void next_phase(const ResultStore& store);
  /// Tells every worker to end; prints the coordinator's time per unit. Idempotent.
  void release();
  int size() const { return messenger_.size(); }

 private:
  std::string rank_name(int rank) const;
  Messenger& messenger_;
  std::vector<int> slots_;  ///< units a worker runs at once (its --jobs)
  std::vector<int> out_;    ///< units handed to a worker and not yet returned
  std::vector<std::string> hosts_;
  bool started_ = false, released_ = false;
  long units_committed_ = 0;
  double busy_seconds_ = 0.0;  ///< receiving, checking, committing, handing out
};

/// Rank 0: tells every worker to end, once per run (also when the run failed before a
/// Coordinator existed, e.g. on a plugin error). arm_stop_workers() begins a run.
void stop_workers(Messenger& messenger);
void arm_stop_workers();

/// A worker: loads the suite, says hello, runs what it is sent until told to stop.
/// 0, or 2 if it could not load the suite (it told the coordinator why).
int serve_suite(const Catalog& catalog, const SuiteArgs& args, Messenger& messenger);

}  // namespace peglab::suite_detail
