#include "peglab/studies/sensitivity.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <limits>
#include <map>
#include <tuple>

#include "peglab/core/errors.hpp"
#include "peglab/stats/compare.hpp"
#include "peglab/stats/stats.hpp"

namespace peglab {
namespace {

constexpr std::size_t kMaxInitialPoints = 1000;

std::string comma_theta(std::string theta) {
  for (std::size_t at = theta.find(';'); at != std::string::npos; at = theta.find(';', at)) {
    theta.replace(at, 1, ", ");
  }
  return theta;
}

}  // namespace

SensitivityStudy::SensitivityStudy(const SuiteContext& context)
    : context_(context), learning_(*context.find<LearningStudy>("learning")) {
  const ExperimentFile& file = context.file();
  file.require_leaf("sensitivity");
  file.require_keys_in("sensitivity", {"groups", "initial", "learners", "seeds", "max_iterations"});
  if (file.has_key("sensitivity", "groups") &&
      file.strings("sensitivity", "groups", true)->empty()) {
    throw InputError(file.where("sensitivity", "groups") + "'groups' names no group");
  }
  groups_ = learning_.groups_of(file, "sensitivity");
  std::size_t width = 0;
  for (const LearningGroup* g : groups_) {
    const auto w = static_cast<std::size_t>(g->base.initial.size());
    if (width != 0 && w != width) {
      throw InputError(file.where("sensitivity", "groups") +
                       fmt::format("the groups learn {} and {} parameters: 'initial' holds "
                                   "vectors of one length, so list groups of one policy",
                                   width, w));
    }
    width = w;
  }
  const auto rows = file.real_rows("sensitivity", "initial", width);
  if (!rows || rows->empty()) {
    throw InputError(file.where("sensitivity", rows ? "initial" : "") +
                     fmt::format("'initial' must list the initial parameter vectors (each of "
                                 "{} numbers), e.g. initial = [[0.0, 0.0], [1.0, 0.0]]",
                                 width));
  }
  if (rows->size() > kMaxInitialPoints) {
    throw InputError(
        file.where("sensitivity", "initial") +
        fmt::format("{} initial vectors: at most {}", rows->size(), kMaxInitialPoints));
  }
  for (const std::vector<double>& row : *rows) {
    initial_.push_back(Eigen::Map<const Eigen::VectorXd>(row.data(), row.size()));
  }
  runs_ = learning_.rerun_settings(file, "sensitivity");
}

std::vector<TableSpec> SensitivityStudy::tables() const {
  TableSpec t{"sensitivity", learning_run_identity_columns(), {"key"}};
  t.columns.insert(t.columns.end(), {{"point", ColumnType::integer}, {"theta0", ColumnType::text}});
  for (Column& c : learning_outcome_columns()) t.columns.push_back(std::move(c));
  return {t};
}

// A group's learning run again, from the index-th initial theta, with the learning run's
// streams (seed, run 0)
Unit SensitivityStudy::sensitivity_unit(const LearningGroup& g, const std::string& backend,
                                        const std::string& learner, std::uint64_t seed,
                                        std::size_t index) const {
  Unit u;
  u.key = fmt::format("sensitivity/{}/{}/{}/{}/{}", g.name, index, backend, learner, seed);
  u.kind = "sensitivity";
  LearningProblem problem = learning_.run_problem(g, backend, learner, seed);
  problem.initial = initial_[index];
  if (runs_.max_iterations > 0) problem.max_iterations = runs_.max_iterations;
  u.expected_cost = LearningStudy::learning_cost(problem);
  NamedValues row = learning_run_identity(u.key, g.name, problem);
  row.insert(row.end(),
             {{"point", static_cast<long long>(index)}, {"theta0", join_theta(problem.initial)}});
  u.run = [problem = std::move(problem), row = std::move(row)] {
    return rerun_rows(problem, "sensitivity", row);
  };
  return u;
}

std::vector<Unit> SensitivityStudy::plan_independent() const {
  std::vector<Unit> units;
  for (const LearningGroup* g : groups_) {
    for (std::size_t i = 0; i < initial_.size(); ++i) {
      for (const std::string& backend : context_.backends()) {
        for (const std::string& learner : runs_.learners_of(*g)) {
          for (std::uint64_t seed : runs_.seeds.empty() ? context_.seeds() : runs_.seeds) {
            units.push_back(sensitivity_unit(*g, backend, learner, seed, i));
          }
        }
      }
    }
  }
  return units;
}

void SensitivityStudy::export_csv(const ResultStore& store,
                                  const std::filesystem::path& csv) const {
  store.export_csv(
      "SELECT grp AS \"group\", policy, backend, learner, point, theta0, seed, learned, "
      "rollouts_to_success, iterations, final_noise_free_cost FROM sensitivity ORDER BY grp, "
      "backend, learner, point, seed",
      (csv / "sensitivity.csv").string());
  const std::filesystem::path path = csv / "sensitivity_summary.csv";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw RunError("cannot write '" + path.string() + "'");
  fmt::print(f,
             "group,backend,learner,point,theta0,learned,runs,rate,wilson_low,wilson_high,"
             "rollouts_median\n");
  for (const auto& row : store.query(
           "SELECT grp, backend, learner, point, theta0, sum(learned), count(*) FROM sensitivity "
           "GROUP BY grp, backend, learner, point ORDER BY grp, backend, learner, point")) {
    const int k = std::stoi(row[5]), n = std::stoi(row[6]);
    const auto [lo, hi] = wilson_interval(k, n);
    std::vector<double> to_success;
    for (const auto& r : store.query(fmt::format(
             "SELECT rollouts_to_success FROM sensitivity WHERE grp = '{}' AND backend = '{}' AND "
             "learner = '{}' AND point = {} AND learned = 1",
             row[0], row[1], row[2], row[3]))) {
      to_success.push_back(std::stod(r[0]));
    }
    fmt::print(f, "{},{},{},{},{},{},{},{},{},{},{}\n", row[0], row[1], row[2], row[3], row[4], k,
               n, static_cast<double>(k) / n, lo, hi,
               to_success.empty() ? "" : fmt::format("{}", quantile(to_success, 0.5)));
  }
  if (std::fclose(f) != 0) throw RunError("cannot write '" + path.string() + "'");
}

std::vector<FigureSpec> SensitivityStudy::figures(const ResultStore&) const {
  return {{"sensitivity.png",
           "learned_per_start",
           {},
           "section 6: runs that learned from each initial θ₀ ([sensitivity])"}};
}

void SensitivityStudy::report(const ResultStore& store, ReportWriter& out) const {
  out.line("## Sensitivity to the initial parameters (the seed's section 6)");
  out.line();
  out.line(
      "The learning runs of the groups in [sensitivity] again from each initial θ₀, on every "
      "engine, learner and seed, with the learning run's own random streams (so the noise is "
      "paired across θ₀). Per θ₀: runs that learned the task within the budget, with the "
      "Wilson 95% interval, and the median rollouts to the first success among them. The "
      "claim's test (its verdicts under \"Findings\"): for it, some two θ₀ learn at different "
      "rates (one-sided Fisher exact tests over the ordered pairs, Bonferroni); against it, "
      "every θ₀ learns more than half of the time (one-sided exact binomial tests, "
      "intersection-union). Data: `csv/sensitivity.csv`, `csv/sensitivity_summary.csv`.");
  out.line();
  out.line(
      "| group | engine | learner | θ₀: learned / runs [Wilson 95%], median rollouts | p for, "
      "against (unadjusted) |");
  out.line("|---|---|---|---|---|");
  std::vector<std::tuple<std::string, std::string, std::string>> cases;
  for (const auto& row : store.query("SELECT DISTINCT grp, backend, learner FROM sensitivity ORDER "
                                     "BY grp, backend, learner")) {
    cases.emplace_back(row[0], row[1], row[2]);
  }
  std::vector<Finding> family;
  for (const std::string& b : context_.backends()) {
    for (const auto& [group, backend, learner] : cases) {
      if (backend == b) family.push_back(report_case(store, group, backend, learner, out));
    }
  }
  out.claims(std::move(family));
  out.line();
  const FigureSpec fig = figures(store).front();
  out.figure(fig.file, fig.caption);
}

Finding SensitivityStudy::report_case(const ResultStore& store, const std::string& group,
                                      const std::string& backend, const std::string& learner,
                                      ReportWriter& out) const {
  std::string cells;
  std::vector<std::pair<int, int>> counts;  // (learned, runs) per θ₀
  for (const auto& row : store.query(fmt::format(
           "SELECT point, theta0, sum(learned), count(*) FROM sensitivity WHERE grp = '{}' AND "
           "backend = '{}' AND learner = '{}' GROUP BY point ORDER BY point",
           group, backend, learner))) {
    const int k = std::stoi(row[2]), n = std::stoi(row[3]);
    const auto interval = wilson_interval(k, n);
    counts.emplace_back(k, n);
    std::vector<double> to_success;
    for (const auto& r : store.query(fmt::format(
             "SELECT rollouts_to_success FROM sensitivity WHERE grp = '{}' AND backend = "
             "'{}' AND learner = '{}' AND point = {} AND learned = 1",
             group, backend, learner, row[0]))) {
      to_success.push_back(std::stod(r[0]));
    }
    const std::string median =
        to_success.empty() ? "–" : fmt::format("{:.0f}", quantile(to_success, 0.5));
    cells += fmt::format("{}({}): {}/{} [{:.2f}, {:.2f}], {}", cells.empty() ? "" : "; ",
                         comma_theta(row[1]), k, n, interval.first, interval.second, median);
  }
  std::vector<Comparison> pairs, everywhere;
  for (std::size_t a = 0; a < counts.size(); ++a) {
    everywhere.push_back(compare_rate_to(counts[a].first, counts[a].second, 0.5));
    for (std::size_t c = 0; c < counts.size(); ++c) {
      if (a == c) continue;
      pairs.push_back(
          compare_rates(counts[a].first, counts[a].second, counts[c].first, counts[c].second));
    }
  }
  Finding f;
  f.claim = "section 6: \"the methods are very sensitive to the initial parameters\"";
  f.engine = backend;
  f.scope = group + ", " + learner;
  f.test =
      "some two θ₀ learn at different rates (one-sided Fisher exact tests over the ordered "
      "pairs, Bonferroni); against: every θ₀ learns more than half of the time (exact binomial "
      "tests, intersection-union)";
  if (counts.size() >= 2) {
    f.p_for = some_of(pairs, "").p_for;
    f.p_against = all_of(everywhere, "").p_for;
  }
  f.effect = fmt::format("{} θ₀; see \"Sensitivity to the initial parameters\"", counts.size());
  f.sample = fmt::format("{} runs per θ₀", counts.empty() ? 0 : counts.front().second);
  out.line(fmt::format("| {} | {} | {} | {} | {}, {} |", group, backend, learner, cells,
                       p_text(f.p_for), p_text(f.p_against)));
  return f;
}

StudyEntry SensitivityStudy::entry() {
  StudyEntry e;
  e.name = "sensitivity";
  e.description =
      "[sensitivity]: learning groups' runs again from each initial theta (section 6: \"very "
      "sensitive to the initial parameters\")";
  e.keys = {texts_param("groups", {}, {}, 1, 100, "learning groups (default: all)"),
            reals_param("initial", {}, -1e6, 1e6, 1, 100000,
                        "the starts: an array of full theta_0 vectors"),
            texts_param("learners", {}, {}, 0, 100, "default: the groups'"),
            reals_param("seeds", {}, 0, 1e18, 0, 10000, "default: the suite's"),
            integer_param("max_iterations", 0, 1, 1000000, "default: the group's")};
  e.order = 70;
  e.figures_module = "sensitivity_figures.py";
  e.figures_dir = builtin_figures_dir(PEGLAB_STUDY_SOURCE_DIR);
  e.load = [](SuiteContext& context) -> std::unique_ptr<Study> {
    if (!context.file().has_table("sensitivity")) return nullptr;
    (void)LearningStudy::required(context, "sensitivity", "reruns learning groups");
    return std::make_unique<SensitivityStudy>(context);
  };
  return e;
}

}  // namespace peglab
