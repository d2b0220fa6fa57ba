#pragma once
// The dimensions study (the seed's section 6, "could not learn higher-dimensional
// parameters"): a suite's [dimensions]. One learning group's runs again with p basis
// functions per learned DOF and with each set of learned DOFs (the policy's basis_count and
// learned_dofs parameters; the group's experiment file reloaded per cell with the group's
// sets, the table's sets, then those two):
//
//   [dimensions]
//   group = "dmp"
//   bases = [1, 3, 5, 10]
//   dofs = [["y", "theta"], ["x", "y", "theta"]]   # default: the group's learned DOFs
//   learners = ["reinforce", "pi2"]                # default: the group's
//   seeds = [1, 2, 3]                              # default: the suite's
//   max_iterations = 100                           # default: the group's
//   sets = ["policy.pi2.variance=0.01"]            # for these runs only
//
// Table dimensions; CSVs dimensions.csv and dimensions_summary.csv (per cell: distinct
// runs, runs that learned with the Wilson 95% interval, the median rollouts to success).

#include "peglab/studies/learning.hpp"
#include "peglab/study/study.hpp"

namespace peglab {

class DimensionsStudy final : public Study {
 public:
  static StudyEntry entry();
  explicit DimensionsStudy(const SuiteContext& context);

  std::vector<TableSpec> tables() const override;
  std::vector<Unit> plan_independent() const override;
  void export_csv(const ResultStore& store, const std::filesystem::path& csv_dir) const override;
  std::vector<FigureSpec> figures(const ResultStore& store) const override;
  void report(const ResultStore& store, ReportWriter& out) const override;

 private:
  // one cell: the group's problem with `bases` per learned DOF and these DOFs
  struct Cell {
    int bases = 1;
    std::vector<std::string> dofs;
    LearningGroup group;  ///< name and learners as the study runs them
  };
  Cell load_cell(const LearningGroup& g, int bases, const std::vector<std::string>& dofs,
                 const std::vector<std::string>& sets) const;
  std::vector<std::int64_t> load_bases() const;
  Unit dimension_unit(const Cell& cell, const std::string& backend, const std::string& learner,
                      std::uint64_t seed) const;
  void report_engine(const ResultStore& store, const std::string& backend,
                     const std::vector<std::string>& bases, ReportWriter& out,
                     std::vector<std::string>& pooled_lines, std::vector<Finding>& findings) const;
  const SuiteContext& context_;
  const LearningStudy& learning_;
  std::vector<Cell> cells_;
  RerunSettings runs_;
};

}  // namespace peglab
