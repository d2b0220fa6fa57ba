#include "peglab/studies/dimensions.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "peglab/core/errors.hpp"
#include "peglab/experiments/settings.hpp"

namespace peglab {

DimensionsStudy::DimensionsStudy(const SuiteContext& context)
    : context_(context), learning_(*context.find<LearningStudy>("learning")) {
  const ExperimentFile& file = context.file();
  file.require_leaf("dimensions");
  file.require_keys_in("dimensions",
                       {"group", "bases", "dofs", "learners", "seeds", "max_iterations", "sets"});
  const auto name = file.string("dimensions", "group");
  if (!name) {
    throw InputError(file.where("dimensions", "") +
                     "[dimensions] needs 'group', the learning group to run again");
  }
  const LearningGroup* g = learning_.group(*name);
  if (g == nullptr) {
    throw InputError(file.where("dimensions", "group") + "no [learning." + *name +
                     "] in this suite");
  }
  const ParamSet& policy = g->base.policy_params;
  if (!policy.has("basis_count") || !policy.has("learned_dofs")) {
    throw InputError(file.where("dimensions", "group") + "[learning." + *name +
                     "] learns policy '" + g->base.policy_name +
                     "', which has no 'basis_count' and 'learned_dofs' parameters: [dimensions] "
                     "varies those");
  }
  const std::vector<std::int64_t> bases = load_bases();
  const std::vector<std::vector<std::string>> dof_sets =
      file.string_rows("dimensions", "dofs")
          .value_or(std::vector<std::vector<std::string>>{policy.texts("learned_dofs")});
  for (std::size_t i = 0; i < dof_sets.size(); ++i) {
    if (std::find(dof_sets.begin(), dof_sets.begin() + static_cast<std::ptrdiff_t>(i),
                  dof_sets[i]) != dof_sets.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw InputError(file.where("dimensions", "dofs") + "'dofs' lists one set of DOFs twice");
    }
  }
  runs_ = learning_.rerun_settings(file, "dimensions");
  const std::vector<std::string> sets =
      file.strings("dimensions", "sets").value_or(std::vector<std::string>{});
  for (const std::int64_t p : bases) {
    for (const std::vector<std::string>& dofs : dof_sets) {
      cells_.push_back(load_cell(*g, static_cast<int>(p), dofs, sets));
    }
  }
}

std::vector<std::int64_t> DimensionsStudy::load_bases() const {
  const ExperimentFile& file = context_.file();
  const auto bases = file.integers("dimensions", "bases");
  if (!bases || bases->empty()) {
    throw InputError(file.where("dimensions", bases ? "bases" : "") +
                     "'bases' must list the numbers of basis functions per learned DOF, e.g. "
                     "bases = [1, 3, 5, 10]");
  }
  for (const std::int64_t p : *bases) {
    if (p < 1 || p > 100) {
      throw InputError(file.where("dimensions", "bases") +
                       fmt::format("{} basis functions: each must be in [1, 100]", p));
    }
  }
  require_unique(file, "dimensions", "bases", *bases);
  return *bases;
}

// The group's file reloaded with the group's sets, the table's, then the cell's basis
// count and learned DOFs, so that an error in a cell names the assignment that made it
DimensionsStudy::Cell DimensionsStudy::load_cell(const LearningGroup& g, int bases,
                                                 const std::vector<std::string>& dofs,
                                                 const std::vector<std::string>& sets) const {
  const ExperimentFile& file = context_.file();
  const std::string at = file.where("dimensions", "");  // "<suite file>:<line>: "
  const std::string origin = at.substr(0, at.size() - 2);
  Cell cell;
  cell.bases = bases;
  cell.dofs = dofs;
  cell.group.name = g.name;
  cell.group.experiment_path = g.experiment_path;
  cell.group.learners = runs_.learners_of(g);
  cell.group.sets = g.sets;
  cell.group.sets.insert(cell.group.sets.end(), sets.begin(), sets.end());
  std::string list;
  for (const std::string& d : dofs) list += (list.empty() ? "\"" : ", \"") + d + "\"";
  cell.group.sets.push_back(fmt::format("policy.basis_count={}", bases));
  cell.group.sets.push_back("policy.learned_dofs=[" + list + "]");
  cell.group.experiment = std::make_shared<ExperimentFile>(ExperimentFile::load(g.experiment_path));
  for (const std::string& assignment : cell.group.sets) {
    apply_experiment_sets(*cell.group.experiment, context_.catalog(), {assignment},
                          origin + ": [dimensions] cell '" + assignment + "'");
  }
  cell.group.base = load_learning_problem(context_.catalog(), *cell.group.experiment);
  cell.group.base.max_iterations =
      runs_.max_iterations > 0 ? runs_.max_iterations : g.base.max_iterations;
  return cell;
}

std::vector<TableSpec> DimensionsStudy::tables() const {
  TableSpec t{"dimensions",
              {{"key", ColumnType::text},
               {"grp", ColumnType::text},
               {"backend", ColumnType::text},
               {"learner", ColumnType::text},
               {"seed", ColumnType::integer},
               {"bases", ColumnType::integer},
               {"dofs", ColumnType::text},
               {"parameters", ColumnType::integer}},
              {"key"}};
  for (Column& c : learning_outcome_columns()) t.columns.push_back(std::move(c));
  return {t};
}

// A cell's learning run, with the streams of the learning run of this seed: at the group's
// own bases and DOFs it is the learning run
Unit DimensionsStudy::dimension_unit(const Cell& cell, const std::string& backend,
                                     const std::string& learner, std::uint64_t seed) const {
  Unit u;
  std::string dofs;
  for (const std::string& d : cell.dofs) dofs += (dofs.empty() ? "" : "+") + d;
  u.key = fmt::format("dimensions/{}/{}/{}/{}/{}/{}", cell.group.name, cell.bases, dofs, backend,
                      learner, seed);
  u.kind = "dimensions";
  LearningProblem problem = learning_.run_problem(cell.group, backend, learner, seed);
  u.expected_cost = LearningStudy::learning_cost(problem);
  NamedValues row = {{"key", u.key},
                     {"grp", cell.group.name},
                     {"backend", problem.backend_name},
                     {"learner", problem.learner_name},
                     {"seed", static_cast<long long>(problem.seed)},
                     {"bases", static_cast<long long>(cell.bases)},
                     {"dofs", dofs},
                     {"parameters", static_cast<long long>(problem.initial.size())}};
  u.run = [problem = std::move(problem), row = std::move(row)] {
    return rerun_rows(problem, "dimensions", row);
  };
  return u;
}

std::vector<Unit> DimensionsStudy::plan_independent() const {
  std::vector<Unit> units;
  for (const Cell& cell : cells_) {
    for (const std::string& backend : context_.backends()) {
      for (const std::string& learner : cell.group.learners) {
        for (std::uint64_t seed : runs_.seeds.empty() ? context_.seeds() : runs_.seeds) {
          units.push_back(dimension_unit(cell, backend, learner, seed));
        }
      }
    }
  }
  return units;
}

StudyEntry DimensionsStudy::entry() {
  StudyEntry e;
  e.name = "dimensions";
  e.description =
      "[dimensions]: a learning group's runs again per basis count and set of learned DOFs "
      "(section 6: \"could not learn higher-dimensional parameters\")";
  e.keys = {text_param("group", "", {}, "the learning group to run again"),
            reals_param("bases", {}, 1, 100, 1, 100, "basis functions per learned DOF"),
            texts_param("dofs", {}, {}, 0, 100, "arrays of DOF names (default: the group's)"),
            texts_param("learners", {}, {}, 0, 100, "default: the group's"),
            reals_param("seeds", {}, 0, 1e18, 0, 10000, "default: the suite's"),
            integer_param("max_iterations", 0, 1, 1000000, "default: the group's"),
            texts_param("sets", {}, {}, 0, 100, "changes of the group's file for these runs")};
  e.order = 80;
  e.figures_module = "dimensions_figures.py";
  e.figures_dir = builtin_figures_dir(PEGLAB_STUDY_SOURCE_DIR);
  e.load = [](SuiteContext& context) -> std::unique_ptr<Study> {
    if (!context.file().has_table("dimensions")) return nullptr;
    (void)LearningStudy::required(context, "dimensions", "reruns a learning group");
    return std::make_unique<DimensionsStudy>(context);
  };
  return e;
}

}  // namespace peglab
