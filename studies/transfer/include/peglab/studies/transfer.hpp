#pragma once
// The transfer study: every policy that learned the task on its engine (the learning study's
// runs), run noise-free on every engine of the suite, at the learning step and, with a
// refinement study, at its reference step. On for every suite with learning groups; a
// [transfer] table holds no keys. Table transfer; CSVs transfer.csv and transfer_summary.csv
// (successes / policies per group, learner, source, target and step role).

#include "peglab/study/study.hpp"

namespace peglab {

class LearningStudy;
struct LearningGroup;

class TransferStudy final : public Study {
 public:
  static StudyEntry entry();
  explicit TransferStudy(const SuiteContext& context);

  std::vector<TableSpec> tables() const override;
  std::vector<Unit> plan_dependent(const ResultStore& store) const override;
  long dependent_count() const override;
  void export_csv(const ResultStore& store, const std::filesystem::path& csv_dir) const override;
  std::vector<FigureSpec> figures(const ResultStore& store) const override;
  void report(const ResultStore& store, ReportWriter& out) const override;

 private:
  Unit transfer_unit(const LearningGroup& g, const std::string& source, const std::string& learner,
                     std::uint64_t seed, const ResultStore& store) const;
  int reference_substeps() const;  // 0 without a refinement study
  std::string matrix(const ResultStore& store, const std::string& group,
                     const std::string& role) const;
  void report_reference(const ResultStore& store, ReportWriter& out) const;
  void report_differences(const ResultStore& store, ReportWriter& out) const;
  const SuiteContext& context_;
  const LearningStudy& learning_;
};

}  // namespace peglab
