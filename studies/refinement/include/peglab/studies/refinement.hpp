#pragma once
// The refinement study (docs/physics-step.md): a suite's [refinement]. Episodes of an
// experiment's policy at given parameter points refined on every engine over a ladder of
// physics steps (peglab/experiments/refine.hpp), the landscape's value grid rerun at finer
// steps (the reference step among them), and the grid points whose outcome may be
// indeterminate probed with perturbed starts:
//
//   [refinement]
//   experiment = "seed_dmp.toml"   # default: the landscape's
//   substeps = [4, 8, 16, 32, 64, 128, 256]
//   points = [[0.1151, -0.1921], [1.5, 0.0]]
//   tolerance = 0.01               # [m, rad] deviation from the finest run: converged
//   reference_substeps = 128       # the finer step the grid and transfer rerun at
//   landscape_substeps = [64]      # further steps of the value grid
//   perturb = 1e-6                 # start perturbations [m, rad]
//   samples = 4                    # perturbed reruns per rung
//   probe_samples = 4              # perturbed reruns of suspect grid points
//
// Tables refinement, refinement_pairs and probes (the grid reruns go into the landscape
// study's table); its report part, "Discretisation", splits an engine gap into the
// discretisation gap and the model gap.

#include <string>
#include <vector>

#include "peglab/experiments/learning.hpp"
#include "peglab/experiments/refine.hpp"
#include "peglab/study/study.hpp"

namespace peglab {

class LandscapeStudy;

class StepRefinementStudy final : public Study {
 public:
  static StudyEntry entry();
  explicit StepRefinementStudy(const SuiteContext& context);

  /// The finer step the landscape and the learned policies are rerun at.
  int reference_substeps() const { return reference_substeps_; }

  std::vector<TableSpec> tables() const override;
  std::vector<StudyInput> inputs() const override;
  std::vector<Unit> plan_independent() const override;
  std::vector<Unit> plan_dependent(const ResultStore& store) const override;
  long dependent_count() const override;
  void export_csv(const ResultStore& store, const std::filesystem::path& csv_dir) const override;
  std::vector<FigureSpec> figures(const ResultStore& store) const override;
  void report(const ResultStore& store, ReportWriter& out) const override;

 private:
  void load_ladder();
  void load_numbers();
  void load_landscape_steps();
  Unit refine_unit(std::size_t index) const;
  Unit probe_unit(const std::string& backend, const ResultStore& store) const;
  const LandscapeStudy* landscape() const;
  int production_substeps() const;  // the value grid's own step (the experiment's)
  void headline(const ResultStore& store, ReportWriter& out) const;
  void report_points(const ResultStore& store, ReportWriter& out) const;
  void report_pairs(const ResultStore& store, ReportWriter& out) const;
  void report_converged(const ResultStore& store, ReportWriter& out) const;
  void report_grids(const ResultStore& store, ReportWriter& out) const;
  void report_grid_ladder(const ResultStore& store, ReportWriter& out) const;
  void report_grid_pairs(const ResultStore& store, ReportWriter& out) const;
  void report_warnings(const ResultStore& store, ReportWriter& out) const;
  void report_probes(const ResultStore& store, ReportWriter& out) const;

  const SuiteContext& context_;
  std::string experiment_path_;
  std::shared_ptr<ExperimentFile> experiment_;
  LearningProblem base_;
  RefinementSettings settings_;
  std::vector<Eigen::VectorXd> points_;  ///< parameter vectors of the experiment's policy
  int reference_substeps_ = 0;
  std::vector<int> landscape_substeps_;  ///< every step the value grid is rerun at
  int probe_samples_ = 0;
};

}  // namespace peglab
