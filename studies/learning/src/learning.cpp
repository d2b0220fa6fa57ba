#include "peglab/studies/learning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "peglab/core/errors.hpp"
#include "peglab/experiments/settings.hpp"
#include "peglab/stats/stats.hpp"

namespace peglab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double number(const std::string& text) { return text.empty() ? kNaN : std::stod(text); }

// One learning run's physics steps at most: 1e10 is about 4 hours of Box2D (1.3 µs a
// step); the full suite's largest run takes 2.3e7
constexpr double kMaxRunSteps = 1e10;

const std::vector<std::string> kGroupKeys = {"experiment", "learners", "max_iterations", "sets"};

std::string run_key(const std::string& group, const std::string& backend,
                    const std::string& learner, std::uint64_t seed) {
  return fmt::format("learn/{}/{}/{}/{}", group, backend, learner, seed);
}

TableSpec runs_table() {
  TableSpec t{"learning_runs", learning_run_identity_columns(), {"key"}};
  for (Column& c : learning_outcome_columns()) t.columns.push_back(std::move(c));
  t.columns.push_back({"theta", ColumnType::text});
  return t;
}

TableSpec iterations_table() {
  TableSpec t{"learning_iterations", learning_run_identity_columns(), {"key", "iteration"}};
  t.columns.insert(t.columns.end(), {{"iteration", ColumnType::integer},
                                     {"rollouts", ColumnType::integer},
                                     {"batch_mean_cost", ColumnType::real},
                                     {"noise_free_cost", ColumnType::real},
                                     {"success", ColumnType::integer},
                                     {"excluded", ColumnType::integer}});
  return t;
}

// A learning group's name is part of file names (fig5_<group>.png)
void check_group_name(const ExperimentFile& file, const std::string& name) {
  if (name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
      std::string::npos) {
    throw InputError(file.where("learning." + name, "") +
                     "a learning group's name may hold only letters, digits, '_' and '-': "
                     "[learning." +
                     name + "]");
  }
}

}  // namespace

NamedValues learning_run_identity(const std::string& key, const std::string& group,
                                  const LearningProblem& problem) {
  return {{"key", key},
          {"grp", group},
          {"policy", problem.policy_name},
          {"backend", problem.backend_name},
          {"learner", problem.learner_name},
          {"seed", static_cast<long long>(problem.seed)}};
}

std::vector<Column> learning_run_identity_columns() {
  return {{"key", ColumnType::text},     {"grp", ColumnType::text},
          {"policy", ColumnType::text},  {"backend", ColumnType::text},
          {"learner", ColumnType::text}, {"seed", ColumnType::integer}};
}

NamedValues learning_outcome(const LearningResult& r) {
  const IterationRecord& last = r.records.back();
  const IterationRecord* first = r.first_success();
  return {{"learned", static_cast<long long>(r.learned)},
          {"rollouts_to_success",
           first ? StoreValue{static_cast<long long>(first->rollouts)} : StoreValue{}},
          {"iterations", static_cast<long long>(last.iteration)},
          {"final_noise_free_cost", last.noise_free_cost}};
}

std::vector<Column> learning_outcome_columns() {
  return {{"learned", ColumnType::integer},
          {"rollouts_to_success", ColumnType::integer},
          {"iterations", ColumnType::integer},
          {"final_noise_free_cost", ColumnType::real}};
}

std::vector<StoreRows> rerun_rows(const LearningProblem& problem, const std::string& table,
                                  NamedValues columns) {
  const LearningResult r = run_learning(problem, {}, &suite_stop_flag());
  if (r.stopped) return {};
  for (auto& v : learning_outcome(r)) columns.push_back(std::move(v));
  StoreRows rows(table);
  rows.add(columns);
  return {rows};
}

const LearningStudy& LearningStudy::required(const SuiteContext& context, const std::string& table,
                                             const std::string& what) {
  const auto* learning = context.find<LearningStudy>("learning");
  if (learning == nullptr || learning->groups().empty()) {
    throw InputError(context.file().where(table, "") + "[" + table + "] " + what +
                     ": the suite has no [learning.<group>]");
  }
  return *learning;
}

LearningStudy::LearningStudy(const SuiteContext& context) : context_(context) {
  const ExperimentFile& file = context.file();
  file.require_keys_in("learning", {});  // keys belong in a group's table
  for (const std::string& name : file.subtables("learning")) groups_.push_back(load_group(name));
}

LearningGroup LearningStudy::load_group(const std::string& name) const {
  const ExperimentFile& file = context_.file();
  const Catalog& catalog = context_.catalog();
  const std::string table = "learning." + name;
  file.require_leaf(table);
  file.require_keys_in(table, kGroupKeys);
  check_group_name(file, name);
  LearningGroup g;
  g.name = name;
  g.experiment = context_.experiment(table, g.experiment_path);
  // "table.key=value" changes of the experiment file for this group only (an ablation)
  g.sets = file.strings(table, "sets").value_or(std::vector<std::string>{});
  const std::string at = file.where(table, "sets");  // "<suite file>:<line>: "
  for (const std::string& assignment : g.sets) {
    apply_experiment_sets(
        *g.experiment, catalog, {assignment},
        at.substr(0, at.size() - 2) + ": " + table + ".sets '" + assignment + "'");
  }
  g.base = load_learning_problem(catalog, *g.experiment);
  if (auto n = file.integer(table, "max_iterations")) {  // a budget for this suite only
    if (*n < 1 || *n > 1000000) {
      throw InputError(file.where(table, "max_iterations") +
                       "'max_iterations' must be in [1, 1000000]");
    }
    g.base.max_iterations = static_cast<int>(*n);
  }
  g.learners =
      file.strings(table, "learners").value_or(std::vector<std::string>{g.base.learner_name});
  for (const std::string& l : g.learners) {
    if (catalog.learners.find(l) == nullptr) {
      throw InputError(file.where(table, "learners") + "unknown learner '" + l +
                       "'; known learners: " + catalog.learners.known_names());
    }
    LearningProblem problem;
    try {
      problem = with_learner(g.base, *g.experiment, l);  // a learner the policy cannot serve
    } catch (const InputError& e) {
      throw InputError(file.where(table, "learners") + "learner '" + l + "': " + e.what());
    }
    // a bound on one run's work: every input can be in range and the product absurd
    const double steps = learning_cost(problem);
    if (steps > kMaxRunSteps) {
      throw InputError(
          file.where(table, file.has_key(table, "max_iterations") ? "max_iterations" : "learners") +
          fmt::format("learner '{}': {} iterations of {:.0f} rollouts is {:.3g} "
                      "physics steps, more than the {:.0e} allowed for one run",
                      l, problem.max_iterations,
                      steps / problem.max_iterations / episode_cost(*problem.task), steps,
                      kMaxRunSteps));
    }
  }
  require_unique(file, table, "learners", g.learners);
  return g;
}

const LearningGroup* LearningStudy::group(const std::string& name) const {
  for (const LearningGroup& g : groups_) {
    if (g.name == name) return &g;
  }
  return nullptr;
}

LearningProblem LearningStudy::run_problem(const LearningGroup& g, const std::string& backend,
                                           const std::string& learner, std::uint64_t seed) const {
  LearningProblem problem = on_backend(with_learner(g.base, *g.experiment, learner),
                                       context_.catalog().backends.at(backend));
  problem.seed = seed;
  problem.jobs = 1;  // the suite runs whole units in parallel instead
  return problem;
}

double LearningStudy::learning_cost(const LearningProblem& problem) {
  const std::unique_ptr<Learner> learner = problem.learner.make(
      problem.learner_params, learner_setup(problem, learner_stream_key(problem.seed, 0)));
  const auto batch = static_cast<double>(learner->ask().size());
  return problem.max_iterations * batch * episode_cost(*problem.task);
}

std::pair<Eigen::VectorXd, bool> LearningStudy::learned_run(
    const ResultStore& store, const std::string& group, const std::string& backend,
    const std::string& learner, std::uint64_t seed, const std::string& who) {
  const std::string key = run_key(group, backend, learner, seed);
  const auto found =
      store.query("SELECT theta, learned FROM learning_runs WHERE key = '" + key + "'");
  if (found.empty()) throw RunError(who + " needs the finished run " + key);
  return {split_theta(found[0][0]), found[0][1] == "1"};
}

std::map<std::string, RunSummary> LearningStudy::summaries(const ResultStore& store,
                                                           const std::string& group,
                                                           const std::string& backend) {
  std::map<std::string, RunSummary> out;
  std::map<std::string, std::set<std::string>> distinct;
  for (const auto& row : store.query(fmt::format(
           "SELECT r.learner, r.learned, r.rollouts_to_success, r.final_noise_free_cost, "
           "r.theta, (SELECT max(i.rollouts) FROM learning_iterations i WHERE i.key = r.key) "
           "FROM learning_runs r WHERE r.grp = '{}' AND r.backend = '{}' ORDER BY r.learner, "
           "r.seed",
           group, backend))) {
    RunSummary& s = out[row[0]];
    ++s.seeds;
    const bool learned = row[1] == "1";
    if (learned) {
      ++s.learned;
      s.rollouts.push_back(number(row[2]));
    }
    s.final_costs.push_back(number(row[3]));
    // censored at the run's last rollout: it learned, if ever, after its budget
    s.to_success.push_back({learned ? number(row[2]) : number(row[5]), learned});
    distinct[row[0]].insert(row[1] + "/" + row[2] + "/" + row[3] + "/" + row[4]);
  }
  for (auto& [learner, s] : out) s.distinct_runs = static_cast<int>(distinct[learner].size());
  return out;
}

std::vector<const LearningGroup*> LearningStudy::groups_of(const ExperimentFile& file,
                                                           const std::string& table) const {
  std::vector<std::string> all;
  for (const LearningGroup& g : groups_) all.push_back(g.name);
  const std::vector<std::string> names = file.strings(table, "groups").value_or(all);
  std::vector<const LearningGroup*> out;
  for (const std::string& name : names) {
    const LearningGroup* g = group(name);
    if (g == nullptr) {
      throw InputError(file.where(table, "groups") + "no [learning." + name + "] in this suite");
    }
    out.push_back(g);
  }
  require_unique(file, table, "groups", names);
  return out;
}

RerunSettings LearningStudy::rerun_settings(const ExperimentFile& file,
                                            const std::string& table) const {
  const Catalog& catalog = context_.catalog();
  RerunSettings r;
  r.learners = file.strings(table, "learners").value_or(std::vector<std::string>{});
  for (const std::string& l : r.learners) {
    if (catalog.learners.find(l) == nullptr) {
      throw InputError(file.where(table, "learners") + "unknown learner '" + l +
                       "'; known learners: " + catalog.learners.known_names());
    }
  }
  require_unique(file, table, "learners", r.learners);
  for (const std::int64_t s : file.integers(table, "seeds").value_or(std::vector<std::int64_t>{})) {
    if (s < 0) throw InputError(file.where(table, "seeds") + "seeds must be >= 0");
    r.seeds.push_back(static_cast<std::uint64_t>(s));
  }
  require_unique(file, table, "seeds", r.seeds);
  if (auto n = file.integer(table, "max_iterations")) {
    if (*n < 1 || *n > 1000000) {
      throw InputError(file.where(table, "max_iterations") +
                       "'max_iterations' must be in [1, 1000000]");
    }
    r.max_iterations = static_cast<int>(*n);
  }
  return r;
}

std::vector<TableSpec> LearningStudy::tables() const { return {runs_table(), iterations_table()}; }

std::vector<StudyInput> LearningStudy::inputs() const {
  std::vector<StudyInput> out;
  for (const LearningGroup& g : groups_) {
    std::string used_by = "[learning." + g.name + "]";
    if (!g.sets.empty()) {
      std::string sets;
      for (const std::string& s : g.sets) sets += (sets.empty() ? "`" : "`, `") + s;
      used_by += " (with " + sets + "`)";
    }
    out.push_back({g.experiment_path, g.experiment->canonical(), used_by});
  }
  return out;
}

Unit LearningStudy::learning_unit(const LearningGroup& g, const std::string& backend,
                                  const std::string& learner, std::uint64_t seed) const {
  Unit u;
  u.key = run_key(g.name, backend, learner, seed);
  u.kind = "learning";
  LearningProblem problem = run_problem(g, backend, learner, seed);
  u.expected_cost = learning_cost(problem);
  u.run = [problem = std::move(problem), key = u.key, group = g.name]() -> std::vector<StoreRows> {
    const LearningResult r = run_learning(problem, {}, &suite_stop_flag());
    if (r.stopped) return {};
    const NamedValues who = learning_run_identity(key, group, problem);
    StoreRows iterations("learning_iterations");
    for (const IterationRecord& rec : r.records) {
      NamedValues row = who;
      row.insert(row.end(), {{"iteration", static_cast<long long>(rec.iteration)},
                             {"rollouts", static_cast<long long>(rec.rollouts)},
                             {"batch_mean_cost", rec.batch_mean_cost},
                             {"noise_free_cost", rec.noise_free_cost},
                             {"success", static_cast<long long>(rec.success)},
                             {"excluded", static_cast<long long>(rec.excluded)}});
      iterations.add(row);
    }
    // the learned policy (the first that succeeded) is what later studies run; with the
    // default stop rule it is also the last theta
    const IterationRecord* first = r.first_success();
    NamedValues run = who;
    for (auto& v : learning_outcome(r)) run.push_back(std::move(v));
    run.emplace_back("theta", join_theta(first ? first->theta : r.records.back().theta));
    StoreRows runs("learning_runs");
    runs.add(run);
    return {iterations, runs};
  };
  return u;
}

std::vector<Unit> LearningStudy::plan_independent() const {
  std::vector<Unit> units;
  for (const LearningGroup& g : groups_) {
    for (const std::string& backend : context_.backends()) {
      for (const std::string& learner : g.learners) {
        for (std::uint64_t seed : context_.seeds()) {
          units.push_back(learning_unit(g, backend, learner, seed));
        }
      }
    }
  }
  return units;
}

StudyEntry LearningStudy::entry() {
  StudyEntry e;
  e.name = "learning";
  e.description =
      "[learning.<group>]: an experiment file's problem learned by each learner on every engine "
      "and seed (Fig. 5)";
  e.keys = {text_param("experiment", "", {}, "the experiment file, relative to the suite file"),
            texts_param("learners", {}, {}, 0, 100, "default: the file's learner"),
            integer_param("max_iterations", 0, 1, 1000000, "default: the file's"),
            texts_param("sets", {}, {}, 0, 100, "changes of the file, as `peglab learn --set`")};
  e.order = 10;
  e.figures_module = "learning_figures.py";
  e.figures_dir = builtin_figures_dir(PEGLAB_STUDY_SOURCE_DIR);
  e.load = [](SuiteContext& context) -> std::unique_ptr<Study> {
    if (!context.file().has_table("learning")) return nullptr;
    return std::make_unique<LearningStudy>(context);
  };
  return e;
}

}  // namespace peglab
