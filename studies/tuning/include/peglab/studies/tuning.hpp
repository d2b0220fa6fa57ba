#pragma once
// The tuning study: a declared protocol that tunes each learner of the named learning
// groups before the learners are compared, so that a comparison is of methods and not of
// settings chosen by hand for some and left at defaults for others (docs/statistics.md).
//
//   [tuning]
//   groups = ["dmp", "linear"]    # default: every learning group
//   seeds = [101, 102, 103]       # tuning seeds: disjoint from the suite's (checked)
//   rollouts = 1000               # the budget of every learner, in rollouts (default:
//                                 # each learner's, the group's max_iterations batches)
//   [tuning.pibb]                 # one table per tuned learner: a grid of one setting
//   set = "learner.pibb.variance" # a `peglab learn --set` key
//   values = [0.001, 0.01, 0.1]
//   groups = ["dmp"]              # default: all of [tuning]'s (a policy the learner serves)
//
// Phase 1: every (group, engine, learner, value, tuning seed) learned within the budget.
// The choice per group, engine and learner: the value with the most tuning seeds learned,
// then the fewest rollouts to success on average (a run that did not learn counts the
// whole budget), then the lower median final cost, then the first in the grid. Phase 2:
// the chosen value learned on the suite's seeds, the reported runs. Table tuning_runs
// (both phases, each row with its value); CSVs tuning_runs.csv and tuning_choices.csv; the
// report part states the grid, the choice and the tuned success beside the untuned
// learning group's, with Fisher's exact test between them.

#include <algorithm>
#include <string>
#include <vector>

#include "peglab/studies/learning.hpp"
#include "peglab/study/study.hpp"

namespace peglab {

/// One learner's grid.
struct TuningGrid {
  std::string learner;
  std::string key;  ///< the setting, as `--set` spells it
  std::vector<double> values;
  std::vector<std::string> groups;  ///< the groups it is tuned on (empty: all of [tuning]'s)
  bool tunes(const std::string& group) const {
    return groups.empty() || std::find(groups.begin(), groups.end(), group) != groups.end();
  }
};

/// The chosen value of one (group, engine, learner), with what the tuning seeds gave.
struct TuningChoice {
  std::size_t index = 0;              ///< into the grid's values
  std::vector<int> learned;           ///< per value: tuning seeds learned
  std::vector<double> mean_rollouts;  ///< per value: rollouts to success, budget if not
  bool complete = false;              ///< every tuning run of the grid finished
};

class TuningStudy final : public Study {
 public:
  static StudyEntry entry();
  explicit TuningStudy(const SuiteContext& context);

  std::vector<TableSpec> tables() const override;
  std::vector<Unit> plan_independent() const override;
  std::vector<Unit> plan_dependent(const ResultStore& store) const override;
  long dependent_count() const override;
  void export_csv(const ResultStore& store, const std::filesystem::path& csv_dir) const override;
  void report(const ResultStore& store, ReportWriter& out) const override;

  /// The choice for one group, engine and grid from the phase-1 runs in the store.
  TuningChoice choice(const ResultStore& store, const LearningGroup& g, const std::string& backend,
                      const TuningGrid& grid) const;
  const std::vector<TuningGrid>& grids() const { return grids_; }

 private:
  LearningProblem problem(const LearningGroup& g, const std::string& backend,
                          const TuningGrid& grid, std::size_t index, std::uint64_t seed) const;
  Unit unit(const LearningGroup& g, const std::string& backend, const TuningGrid& grid,
            std::size_t index, std::uint64_t seed, const std::string& phase) const;
  void report_group(const ResultStore& store, const LearningGroup& g, ReportWriter& out) const;

  const SuiteContext& context_;
  std::vector<const LearningGroup*> groups_;
  std::vector<std::uint64_t> seeds_;
  long rollouts_ = 0;  ///< 0: each learner's own budget
  std::vector<TuningGrid> grids_;
};

}  // namespace peglab
