#pragma once
// The sensitivity study (the seed's section 6, "very sensitive to the initial parameters"):
// a suite's [sensitivity]. The learning runs of the named groups again from each initial
// theta, with the learning run's own random streams (so at the experiment's own theta_0 the
// run is the learning run, and between starts the noise is paired):
//
//   [sensitivity]
//   groups = ["dmp"]                        # default: every group (one policy's width)
//   initial = [[0.0, 0.0], [1.0, 0.3]]      # the starts, each a full theta_0
//   learners = ["reinforce"]                # default: the group's
//   seeds = [1, 2, 3]                       # default: the suite's
//   max_iterations = 100                    # default: the group's
//
// Table sensitivity; CSVs sensitivity.csv and sensitivity_summary.csv (per start: runs that
// learned with the Wilson 95% interval, the median rollouts to success).

#include "peglab/studies/learning.hpp"
#include "peglab/study/study.hpp"

namespace peglab {

class SensitivityStudy final : public Study {
 public:
  static StudyEntry entry();
  explicit SensitivityStudy(const SuiteContext& context);

  std::vector<TableSpec> tables() const override;
  std::vector<Unit> plan_independent() const override;
  void export_csv(const ResultStore& store, const std::filesystem::path& csv_dir) const override;
  std::vector<FigureSpec> figures(const ResultStore& store) const override;
  void report(const ResultStore& store, ReportWriter& out) const override;

 private:
  Unit sensitivity_unit(const LearningGroup& g, const std::string& backend,
                        const std::string& learner, std::uint64_t seed, std::size_t index) const;
  /// The case's table row, and its finding.
  Finding report_case(const ResultStore& store, const std::string& group,
                      const std::string& backend, const std::string& learner,
                      ReportWriter& out) const;
  const SuiteContext& context_;
  const LearningStudy& learning_;
  std::vector<const LearningGroup*> groups_;
  std::vector<Eigen::VectorXd> initial_;
  RerunSettings runs_;
};

}  // namespace peglab
