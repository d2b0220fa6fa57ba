#include "peglab/studies/tuning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "peglab/core/errors.hpp"
#include "peglab/experiments/settings.hpp"
#include "peglab/stats/stats.hpp"

namespace peglab {
namespace {

constexpr std::size_t kMaxValues = 100;

std::string unit_key(const std::string& phase, const std::string& group, const std::string& backend,
                     const std::string& learner, std::size_t index, std::uint64_t seed) {
  return fmt::format("tuning/{}/{}/{}/{}/{}/{}", phase, group, backend, learner, index, seed);
}

TuningGrid load_grid(const ExperimentFile& file, const Catalog& catalog,
                     const std::string& learner) {
  const std::string table = "tuning." + learner;
  file.require_leaf(table);
  file.require_keys_in(table, {"set", "values", "groups"});
  if (catalog.learners.find(learner) == nullptr) {
    throw InputError(file.where(table, "") + "unknown learner '" + learner +
                     "'; known learners: " + catalog.learners.known_names());
  }
  TuningGrid grid;
  grid.learner = learner;
  grid.key = file.string(table, "set").value_or("");
  if (grid.key.empty() || grid.key.find('=') != std::string::npos) {
    throw InputError(file.where(table, grid.key.empty() ? "" : "set") +
                     "'set' must name the tuned setting as `peglab learn --set` does, without "
                     "a value, e.g. set = \"learner." +
                     learner + ".variance\"");
  }
  grid.values = file.reals(table, "values").value_or(std::vector<double>{});
  if (grid.values.empty() || grid.values.size() > kMaxValues) {
    throw InputError(file.where(table, grid.values.empty() ? "" : "values") +
                     fmt::format("'values' must list 1 to {} values of {}", kMaxValues, grid.key));
  }
  require_unique(file, table, "values", grid.values);
  grid.groups = file.strings(table, "groups").value_or(std::vector<std::string>{});
  return grid;  // every value is loaded (and so checked) by the study's constructor
}

}  // namespace

TuningStudy::TuningStudy(const SuiteContext& context) : context_(context) {
  const ExperimentFile& file = context.file();
  file.require_keys_in("tuning", {"groups", "seeds", "rollouts"});
  groups_ = LearningStudy::required(context, "tuning", "tunes learning groups' learners")
                .groups_of(file, "tuning");
  for (const std::int64_t s :
       file.integers("tuning", "seeds").value_or(std::vector<std::int64_t>{})) {
    if (s < 0) throw InputError(file.where("tuning", "seeds") + "seeds must be >= 0");
    const auto seed = static_cast<std::uint64_t>(s);
    const auto& reported = context.seeds();
    if (std::find(reported.begin(), reported.end(), seed) != reported.end()) {
      throw InputError(file.where("tuning", "seeds") +
                       fmt::format("tuning seed {} is also a seed of the suite: the settings "
                                   "must be chosen on seeds disjoint from the reported ones",
                                   seed));
    }
    seeds_.push_back(seed);
  }
  if (seeds_.empty()) {
    throw InputError(file.where("tuning", file.has_key("tuning", "seeds") ? "seeds" : "") +
                     "[tuning] needs 'seeds': tuning seeds, disjoint from the suite's");
  }
  require_unique(file, "tuning", "seeds", seeds_);
  if (auto n = file.integer("tuning", "rollouts")) {
    if (*n < 1 || *n > 100000000) {
      throw InputError(file.where("tuning", "rollouts") + "'rollouts' must be in [1, 1e8]");
    }
    rollouts_ = static_cast<long>(*n);
  }
  for (const std::string& learner : file.subtables("tuning")) {
    grids_.push_back(load_grid(file, context.catalog(), learner));
  }
  if (grids_.empty()) {
    throw InputError(file.where("tuning", "") +
                     "[tuning] tunes no learner: add a [tuning.<learner>] table with 'set' and "
                     "'values'");
  }
  for (const TuningGrid& grid : grids_) {
    for (const std::string& name : grid.groups) {
      if (std::none_of(groups_.begin(), groups_.end(),
                       [&](const LearningGroup* g) { return g->name == name; })) {
        throw InputError(file.where("tuning." + grid.learner, "groups") + "group '" + name +
                         "' is not one of [tuning]'s groups");
      }
    }
  }
  for (const LearningGroup* g : groups_) {  // every value must load: errors now, not later
    for (const TuningGrid& grid : grids_) {
      if (!grid.tunes(g->name)) continue;
      for (std::size_t i = 0; i < grid.values.size(); ++i) {
        try {
          (void)problem(*g, context.backends().front(), grid, i, seeds_.front());
        } catch (const InputError& e) {
          throw InputError(file.where("tuning." + grid.learner, "values") +
                           fmt::format("group {}, {} = {}: {}", g->name, grid.key,
                                       to_text(grid.values[i]), e.what()));
        }
      }
    }
  }
}

LearningProblem TuningStudy::problem(const LearningGroup& g, const std::string& backend,
                                     const TuningGrid& grid, std::size_t index,
                                     std::uint64_t seed) const {
  const Catalog& catalog = context_.catalog();
  // a copy of the group's file with its `sets` applied (reparsed from its canonical text)
  ExperimentFile experiment = ExperimentFile::parse(g.experiment->canonical(), g.experiment_path);
  apply_experiment_sets(experiment, catalog, {grid.key + "=" + to_text(grid.values[index])},
                        "[tuning." + grid.learner + "]");
  LearningProblem base = load_learning_problem(catalog, experiment);
  base.max_iterations = g.base.max_iterations;
  LearningProblem p =
      on_backend(with_learner(base, experiment, grid.learner), catalog.backends.at(backend));
  p.seed = seed;
  p.jobs = 1;
  if (rollouts_ > 0) {  // the same rollout budget for every learner
    const double per_iteration =
        LearningStudy::learning_cost(p) / (p.max_iterations * episode_cost(*p.task));
    p.max_iterations = std::max(1, static_cast<int>(rollouts_ / std::max(1.0, per_iteration)));
  }
  return p;
}

std::vector<TableSpec> TuningStudy::tables() const {
  TableSpec t{"tuning_runs", learning_run_identity_columns(), {"key"}};
  t.columns.insert(t.columns.end(), {{"phase", ColumnType::text},
                                     {"setting", ColumnType::text},
                                     {"value_index", ColumnType::integer},
                                     {"value", ColumnType::real},
                                     {"budget", ColumnType::integer}});
  for (Column& c : learning_outcome_columns()) t.columns.push_back(std::move(c));
  return {t};
}

Unit TuningStudy::unit(const LearningGroup& g, const std::string& backend, const TuningGrid& grid,
                       std::size_t index, std::uint64_t seed, const std::string& phase) const {
  Unit u;
  u.key = unit_key(phase, g.name, backend, grid.learner, index, seed);
  u.kind = "tuning";
  LearningProblem p = problem(g, backend, grid, index, seed);
  u.expected_cost = LearningStudy::learning_cost(p);
  const auto budget = static_cast<long long>(std::llround(u.expected_cost / episode_cost(*p.task)));
  NamedValues row = learning_run_identity(u.key, g.name, p);
  row.insert(row.end(), {{"phase", phase},
                         {"setting", grid.key},
                         {"value_index", static_cast<long long>(index)},
                         {"value", grid.values[index]},
                         {"budget", budget}});
  u.run = [p = std::move(p), row = std::move(row)] { return rerun_rows(p, "tuning_runs", row); };
  return u;
}

std::vector<Unit> TuningStudy::plan_independent() const {
  std::vector<Unit> units;
  for (const LearningGroup* g : groups_) {
    for (const std::string& b : context_.backends()) {
      for (const TuningGrid& grid : grids_) {
        if (!grid.tunes(g->name)) continue;
        for (std::size_t i = 0; i < grid.values.size(); ++i) {
          for (std::uint64_t seed : seeds_) units.push_back(unit(*g, b, grid, i, seed, "tune"));
        }
      }
    }
  }
  return units;
}

TuningChoice TuningStudy::choice(const ResultStore& store, const LearningGroup& g,
                                 const std::string& backend, const TuningGrid& grid) const {
  TuningChoice c;
  const std::size_t n = grid.values.size();
  c.learned.assign(n, 0);
  c.mean_rollouts.assign(n, 0.0);
  std::vector<std::vector<double>> final_costs(n);
  std::size_t runs = 0;
  for (const auto& row : store.query(fmt::format(
           "SELECT value_index, learned, rollouts_to_success, budget, final_noise_free_cost FROM "
           "tuning_runs WHERE phase = 'tune' AND grp = '{}' AND backend = '{}' AND learner = "
           "'{}'",
           g.name, backend, grid.learner))) {
    const auto i = static_cast<std::size_t>(std::stoul(row[0]));
    if (i >= n) continue;
    ++runs;
    const bool learned = row[1] == "1";
    c.learned[i] += learned;
    c.mean_rollouts[i] += std::stod(learned ? row[2] : row[3]) / static_cast<double>(seeds_.size());
    final_costs[i].push_back(row[4].empty() ? std::numeric_limits<double>::infinity()
                                            : std::stod(row[4]));
  }
  c.complete = runs == n * seeds_.size();
  const auto better = [&](std::size_t a, std::size_t b) {  // is a better than b
    if (c.learned[a] != c.learned[b]) return c.learned[a] > c.learned[b];
    if (c.mean_rollouts[a] != c.mean_rollouts[b]) return c.mean_rollouts[a] < c.mean_rollouts[b];
    const double ca = final_costs[a].empty() ? INFINITY : quantile(final_costs[a], 0.5);
    const double cb = final_costs[b].empty() ? INFINITY : quantile(final_costs[b], 0.5);
    return ca < cb;
  };
  for (std::size_t i = 1; i < n; ++i) {
    if (better(i, c.index)) c.index = i;
  }
  return c;
}

std::vector<Unit> TuningStudy::plan_dependent(const ResultStore& store) const {
  std::vector<Unit> units;
  for (const LearningGroup* g : groups_) {
    for (const std::string& b : context_.backends()) {
      for (const TuningGrid& grid : grids_) {
        if (!grid.tunes(g->name)) continue;
        const TuningChoice c = choice(store, *g, b, grid);
        if (!c.complete) continue;  // a stopped phase 1: no choice yet
        for (std::uint64_t seed : context_.seeds()) {
          units.push_back(unit(*g, b, grid, c.index, seed, "report"));
        }
      }
    }
  }
  return units;
}

long TuningStudy::dependent_count() const {
  long pairs = 0;
  for (const LearningGroup* g : groups_) {
    for (const TuningGrid& grid : grids_) pairs += grid.tunes(g->name);
  }
  return pairs * static_cast<long>(context_.backends().size() * context_.seeds().size());
}

StudyEntry TuningStudy::entry() {
  StudyEntry e;
  e.name = "tuning";
  e.description =
      "[tuning]: each learner's setting chosen from a grid on tuning seeds disjoint from the "
      "suite's, then learned with it on the suite's seeds (fair learner comparisons)";
  e.keys = {texts_param("groups", {}, {}, 1, 100, "learning groups (default: all)"),
            reals_param("seeds", {}, 0, 1e18, 1, 10000, "tuning seeds, none of the suite's"),
            integer_param("rollouts", 0, 1, 100000000,
                          "every learner's budget in rollouts (default: each learner's own)")};
  e.order = 15;
  e.load = [](SuiteContext& context) -> std::unique_ptr<Study> {
    if (!context.file().has_table("tuning")) return nullptr;
    (void)LearningStudy::required(context, "tuning", "tunes learning groups' learners");
    return std::make_unique<TuningStudy>(context);
  };
  return e;
}

}  // namespace peglab
