#pragma once
// The filmstrip study (the seed's Fig. 1): on each engine, the learned policy of one
// learning group (its first learned run, by the learner preference) replayed noise-free,
// its actuated body drawn at frames evenly spread over the distance it travels; and a
// rollout player of those episodes side by side (players/learned.html).
//
//   [filmstrip]
//   group = "dmp"                          # default: the first group that tracks no body
//   frames = 8
//   learners = ["pi2", "fd", "reinforce"]  # whose run is shown, in order; then any other
//
// On with a learning group whose task tracks no body besides the actuated one (Fig. 1
// draws one moving body). Table filmstrip; CSVs filmstrip.csv and geometry.csv (the fixed
// bodies, and the actuated one's size).

#include "peglab/study/study.hpp"

namespace peglab {

class LearningStudy;
struct LearningGroup;

class FilmstripStudy final : public Study {
 public:
  static StudyEntry entry();
  FilmstripStudy(const SuiteContext& context, const LearningGroup& group);

  std::vector<TableSpec> tables() const override;
  std::vector<Unit> plan_dependent(const ResultStore& store) const override;
  long dependent_count() const override;
  void export_csv(const ResultStore& store, const std::filesystem::path& csv_dir) const override;
  void write_files(const ResultStore& store, const std::filesystem::path& out_dir) const override;
  std::vector<FigureSpec> figures(const ResultStore& store) const override;
  void report(const ResultStore& store, ReportWriter& out) const override;

  /// The run shown on an engine: the first learned one by the learner preference, lowest
  /// seed first; an empty learner when none learned.
  struct Shown {
    std::string learner;
    std::uint64_t seed = 0;
    Eigen::VectorXd theta;
  };
  Shown shown_run(const ResultStore& store, const std::string& backend) const;

 private:
  Unit filmstrip_unit(const std::string& backend, const ResultStore& store) const;
  std::string actuated_name() const;
  const SuiteContext& context_;
  const LearningGroup& group_;
  int frames_ = 8;
  std::vector<std::string> learners_;
};

}  // namespace peglab
