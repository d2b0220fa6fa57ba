#pragma once
// The disturbance studies (the seed's section 6): a suite's [robustness] (outside pushes,
// any kind) and [stability] (execution noise). Every learned run of the named learning
// groups is rerun on its own engine, noise-free, under the table's disturbances
// (peglab/experiments/disturbances.hpp: kinds, magnitudes, directions, timing), every
// magnitude, the same draws for every policy and engine (common random numbers):
//
//   [robustness]
//   groups = ["dmp", "linear"]     # default: every group
//   kind = "impulse"               # impulse, force or noise ([stability]: noise only)
//   magnitudes = [0, 0.5, 1, 2]
//   direction = "lateral"
//   timing = "window"
//   window = [0.05, 0.5]
//   samples = 20
//   seed = 1
//
// Table robustness / stability (one row per run and magnitude); CSVs <table>.csv (with
// same_policy_as: a bit-identical learned policy counts once) and <table>_summary.csv (per
// engine, policy kind and magnitude: distinct policies, successes / episodes pooled over
// them, the Wilson 95% interval).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "peglab/core/disturbance.hpp"
#include "peglab/study/study.hpp"

namespace peglab {

class LearningStudy;
struct LearningGroup;

/// One magnitude of a policy kind's pooled curve on one engine.
struct PooledPoint {
  double magnitude = 0.0;
  int successes = 0, episodes = 0;
  int policies = 0;  ///< distinct learned policies pooled
  int runs = 0;      ///< learned runs (repeats of a policy included)
};

class DisturbanceStudy final : public Study {
 public:
  /// [robustness] (noise = false) and [stability] (noise = true).
  static StudyEntry entry(bool noise);
  DisturbanceStudy(const SuiteContext& context, std::string table, bool noise,
                   DisturbanceSpec spec);

  bool noise() const { return noise_; }
  const std::string& table() const { return table_; }
  /// Policy kind -> its pooled curve on an engine, by magnitude.
  std::map<std::string, std::vector<PooledPoint>> curves(const ResultStore& store,
                                                         const std::string& backend) const;

  std::vector<TableSpec> tables() const override;
  std::vector<Unit> plan_dependent(const ResultStore& store) const override;
  long dependent_count() const override;
  void export_csv(const ResultStore& store, const std::filesystem::path& csv_dir) const override;
  std::vector<FigureSpec> figures(const ResultStore& store) const override;
  void report(const ResultStore& store, ReportWriter& out) const override;

 private:
  Unit disturbance_unit(const LearningGroup& g, const std::string& backend,
                        const std::string& learner, std::uint64_t seed,
                        const ResultStore& store) const;
  std::string rows_query() const;
  std::optional<Finding> claim_unstable(const std::string& backend, const std::string& policy,
                                        const std::vector<PooledPoint>& points) const;
  const SuiteContext& context_;
  std::string table_;
  bool noise_;
  DisturbanceSpec spec_;
  std::vector<const LearningGroup*> groups_;
};

}  // namespace peglab
