#pragma once
// The learning study: a suite's [learning.<group>] tables. Each group is an experiment file
// (its task, learnable policy and budget, changed for this group by `sets`) learned by its
// learners on every engine and seed of the suite:
//
//   [learning.dmp]
//   experiment = "seed_dmp.toml"
//   learners = ["fd", "reinforce", "pi2"]   # default: the file's learner
//   max_iterations = 300                    # default: the file's
//   sets = ["task.substeps=4"]              # as `peglab learn --set`
//
// One unit per (group, engine, learner, seed), key learn/<group>/<engine>/<learner>/<seed>,
// with the learning run's streams (seed, run 0). Tables learning_runs (one row a run: did it
// learn, rollouts to the first success, the learned theta) and learning_iterations (one row
// an iteration); CSVs of both and learning_summary.csv / learning_curves.csv /
// success_curves.csv (per group, engine and learner: seeds learned, the Kaplan-Meier
// median rollouts to success with its interval; the median and quartiles over seeds of the
// noise-free cost against rollouts, Fig. 5's curves; the fraction of seeds learned against
// rollouts, censored, with its band). Other
// studies rerun its groups' problems and learned policies through this header.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "peglab/experiments/learning.hpp"
#include "peglab/stats/survival.hpp"
#include "peglab/study/study.hpp"

namespace peglab {

struct LearningGroup {
  std::string name;             ///< [learning.<name>]
  std::string experiment_path;  ///< resolved against the suite file's folder
  std::vector<std::string> learners;
  std::vector<std::string> sets;  ///< "table.key=value" applied to the experiment file
  std::shared_ptr<ExperimentFile> experiment;
  LearningProblem base;  ///< as the experiment file says, before backend, learner, seed
};

/// Which run a row is of: key, grp, policy, backend, learner, seed (the first columns of
/// learning_runs, learning_iterations and [sensitivity]'s table), and their declarations.
NamedValues learning_run_identity(const std::string& key, const std::string& group,
                                  const LearningProblem& problem);
std::vector<Column> learning_run_identity_columns();

/// What a learning run ended as: the columns every table of learning runs shares
/// (learning_runs, and the reruns of [sensitivity] and [dimensions]).
NamedValues learning_outcome(const LearningResult& result);
/// Those columns' declarations, in the same order.
std::vector<Column> learning_outcome_columns();

/// A learning problem run again (a rerun of a group's run) as one row of `table`:
/// `columns` (the run's identity and the rerun's own), then its outcome; nothing when the
/// suite is being stopped. What the units of [sensitivity], [dimensions] and [tuning] run.
std::vector<StoreRows> rerun_rows(const LearningProblem& problem, const std::string& table,
                                  NamedValues columns);

/// Per learner, what one group's runs on one engine came to.
struct RunSummary {
  int seeds = 0;
  int learned = 0;
  std::vector<double> rollouts;     ///< to the first success, of the runs that learned
  std::vector<double> final_costs;  ///< every run's last noise-free cost
  /// Every run's rollouts to success, censored at its last rollout when it did not learn
  /// (the Kaplan-Meier data: a run that did not learn counts, docs/statistics.md).
  std::vector<SurvivalObservation> to_success;
  /// Runs that differ (in learned theta, rollouts or cost): 1 for a noise-free learner
  /// such as FD, whose every seed is the same run, so its seeds are not samples.
  int distinct_runs = 0;
};

/// "median [low, high]" of a Kaplan-Meier median, in whole rollouts; ∞ for an end not
/// reached within the data.
std::string km_text(const SurvivalMedian& median);

/// What a study that reruns learning groups ([sensitivity], [dimensions]) may narrow: its
/// own learners, seeds and budget, so that a suite can afford it beside the groups' runs.
struct RerunSettings {
  std::vector<std::string> learners;  ///< empty: the group's
  std::vector<std::uint64_t> seeds;   ///< empty: the suite's
  int max_iterations = 0;             ///< 0: the group's
  const std::vector<std::string>& learners_of(const LearningGroup& g) const {
    return learners.empty() ? g.learners : learners;
  }
};

class LearningStudy final : public Study {
 public:
  static StudyEntry entry();
  /// The suite's learning study, for a study that reruns its groups; InputError at
  /// [table] ("[table] <what>: the suite has no [learning.<group>]") when there is none.
  static const LearningStudy& required(const SuiteContext& context, const std::string& table,
                                       const std::string& what);
  explicit LearningStudy(const SuiteContext& context);

  const std::vector<LearningGroup>& groups() const { return groups_; }
  /// The group called name, or null.
  const LearningGroup* group(const std::string& name) const;
  const SuiteContext& context() const { return context_; }

  /// The group's problem on one engine, with one learner and seed (one thread: a suite runs
  /// whole units in parallel).
  LearningProblem run_problem(const LearningGroup& g, const std::string& backend,
                              const std::string& learner, std::uint64_t seed) const;
  /// Physics steps a learning run of the group may take: its whole budget of iterations,
  /// each a batch of the learner's size (what its first ask() proposes).
  static double learning_cost(const LearningProblem& problem);
  /// The learned theta of a finished run and whether it learned the task (RunError naming
  /// `who` if the run is not in the store).
  static std::pair<Eigen::VectorXd, bool> learned_run(const ResultStore& store,
                                                      const std::string& group,
                                                      const std::string& backend,
                                                      const std::string& learner,
                                                      std::uint64_t seed, const std::string& who);
  /// learner -> summary of one group's runs on one engine.
  static std::map<std::string, RunSummary> summaries(const ResultStore& store,
                                                     const std::string& group,
                                                     const std::string& backend);
  /// The groups a study's `groups` key names (default: every group), checked: each is a
  /// [learning.<name>] of this suite, named once (InputError at the key's line).
  std::vector<const LearningGroup*> groups_of(const ExperimentFile& file,
                                              const std::string& table) const;
  /// A rerunning study's learners, seeds and max_iterations keys, checked.
  RerunSettings rerun_settings(const ExperimentFile& file, const std::string& table) const;

  std::vector<TableSpec> tables() const override;
  std::vector<StudyInput> inputs() const override;
  std::vector<Unit> plan_independent() const override;
  void export_csv(const ResultStore& store, const std::filesystem::path& csv_dir) const override;
  std::vector<FigureSpec> figures(const ResultStore& store) const override;
  void report(const ResultStore& store, ReportWriter& out) const override;

 private:
  void report_aggregates(const ResultStore& store, const LearningGroup& g, ReportWriter& out) const;
  LearningGroup load_group(const std::string& name) const;
  Unit learning_unit(const LearningGroup& g, const std::string& backend, const std::string& learner,
                     std::uint64_t seed) const;
  const SuiteContext& context_;
  std::vector<LearningGroup> groups_;
};

}  // namespace peglab
