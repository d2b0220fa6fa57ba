#pragma once
// The landscape study (the seed's Figs. 2-4): a suite's [landscape]. The noise-free cost of
// an experiment's policy over a grid of its two learned parameters (theta_1, theta_2; the
// seed's theta_y and theta_theta), on every engine, and at arrow roots the update each
// arrow learner would make from one batch of `arrow_rollouts` rollouts:
//
//   [landscape]
//   experiment = "seed_dmp.toml"     # a learnable policy with two learned parameters
//   theta_y = [-2.0, 4.0]            # the first parameter's range
//   theta_theta = [-2.0, 2.0]        # the second's
//   granularity = 0.2                # value grid spacing
//   arrow_granularity = 0.5          # arrow roots' spacing
//   arrow_rollouts = 30              # rollouts per arrow
//   arrow_variance = 0.001           # the policy's exploration variance for the arrows
//   arrow_learners = ["fd", "reinforce", "pi2"]   # default: the experiment's learner
//
// Tables landscape (one row a grid point: cost, success, diverged, impact speed, deepest
// penetration; at the experiment's own step, role "production", and at the refinement's
// steps) and arrows; CSVs of both. Other studies (refinement, transfer, the seed's claims)
// read its grids through this header.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "peglab/experiments/learning.hpp"
#include "peglab/study/study.hpp"

namespace peglab {

/// Grid points lo, lo + step, ... up to hi (inclusive within rounding), computed from the
/// index so every engine and every run sees bit-identical coordinates.
std::vector<double> grid_points(double lo, double hi, double step);

/// One engine's value grid as stored.
struct ValueGrid {
  std::vector<double> ys, thetas;  ///< the two parameters' grid values, sorted
  std::map<std::pair<double, double>, double> cost;
  std::map<std::pair<double, double>, bool> success;
};
/// The grid of one engine at one step role ("production", "reference", "ladder"), or at
/// a number of substeps when substeps > 0.
ValueGrid load_value_grid(const ResultStore& store, const std::string& backend,
                          const std::string& role = "production", int substeps = 0);

/// Jaccard overlap of two success sets over the points both grids hold.
struct Overlap {
  int both = 0, either = 0;
  double value() const;
};
Overlap overlap(const ValueGrid& a, const ValueGrid& b);
/// "0.83 (10/12)", or "– (no success)".
std::string overlap_text(const Overlap& o);

/// Arrows of one learner on one engine that point downhill (positive dot product with
/// -grad V, V from the value grid by central differences at the nearest grid node), in
/// steep and flat parts (slope above or below the median slope at the arrow roots).
struct ArrowStats {
  int steep = 0, steep_down = 0, flat = 0, flat_down = 0, zero = 0;
  double down_fraction() const;
};
std::map<std::string, ArrowStats> arrow_stats(const ResultStore& store, const ValueGrid& grid,
                                              const std::string& backend);

class LandscapeStudy final : public Study {
 public:
  static StudyEntry entry();
  explicit LandscapeStudy(const SuiteContext& context);

  const LearningProblem& base() const { return base_; }
  const std::string& experiment_path() const { return experiment_path_; }
  /// The value grid of one engine at `substeps` per control step (0: the experiment's
  /// own), stored with `role`: a unit of kind "landscape" (the refinement study reruns the
  /// grid at its steps with it).
  Unit value_grid_unit(const std::string& backend, int substeps, const std::string& role) const;
  /// Grid points of the value grid.
  std::size_t grid_size() const;
  std::vector<double> ys() const;
  std::vector<double> thetas() const;

  std::vector<TableSpec> tables() const override;
  std::vector<StudyInput> inputs() const override;
  std::vector<Unit> plan_independent() const override;
  void export_csv(const ResultStore& store, const std::filesystem::path& csv_dir) const override;
  std::vector<FigureSpec> figures(const ResultStore& store) const override;
  void report(const ResultStore& store, ReportWriter& out) const override;

 private:
  void load_ranges();
  void load_arrows();
  LearningProblem arrow_problem(const std::string& learner) const;
  Unit arrow_unit(const std::string& backend, const std::string& learner) const;
  void report_overlap(const ResultStore& store, ReportWriter& out) const;
  void report_arrows(const ResultStore& store, ReportWriter& out) const;
  const SuiteContext& context_;
  std::string experiment_path_;
  std::shared_ptr<ExperimentFile> experiment_;
  LearningProblem base_;
  double y_min_ = -2.0, y_max_ = 4.0, theta_min_ = -2.0, theta_max_ = 2.0;
  double granularity_ = 0.2;
  double arrow_granularity_ = 0.5;
  int arrow_rollouts_ = 30;
  double arrow_variance_ = 0.001;
  std::vector<std::string> arrow_learners_;
};

}  // namespace peglab
