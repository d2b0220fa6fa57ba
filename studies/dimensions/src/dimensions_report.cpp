// The dimensions study's exports, figure and report part.

#include <fmt/format.h>

#include <cstdio>
#include <limits>

#include "peglab/core/errors.hpp"
#include "peglab/stats/compare.hpp"
#include "peglab/stats/stats.hpp"
#include "peglab/studies/dimensions.hpp"

namespace peglab {
namespace {

// Runs of one cell with identical results (learned, iterations, final cost) count once: a
// learner whose rollouts are noise-free (FD) repeats one run for every seed, and repeats are
// not independent trials
struct CellCount {
  int learned = 0, runs = 0, seeds = 0;
  std::vector<double> to_success;  ///< rollouts to success of the distinct learned runs
};

CellCount count_cell(const ResultStore& store, const std::string& where) {
  CellCount c;
  for (const auto& r : store.query(
           "SELECT learned, rollouts_to_success, count(*) FROM dimensions WHERE " + where +
           " GROUP BY dofs, learned, rollouts_to_success, iterations, final_noise_free_cost")) {
    ++c.runs;
    c.seeds += std::stoi(r[2]);
    if (r[0] == "1") {
      ++c.learned;
      c.to_success.push_back(std::stod(r[1]));
    }
  }
  return c;
}

std::string cell_where(const std::string& backend, const std::string& learner,
                       const std::string& dofs, const std::string& bases) {
  return fmt::format("backend = '{}' AND learner = '{}' AND dofs = '{}' AND bases = {}", backend,
                     learner, dofs, bases);
}

}  // namespace

void DimensionsStudy::export_csv(const ResultStore& store, const std::filesystem::path& csv) const {
  store.export_csv(
      "SELECT grp AS \"group\", backend, learner, bases, dofs, parameters, seed, learned, "
      "rollouts_to_success, iterations, final_noise_free_cost FROM dimensions ORDER BY grp, "
      "backend, learner, bases, length(dofs), dofs, seed",
      (csv / "dimensions.csv").string());
  const std::filesystem::path path = csv / "dimensions_summary.csv";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw RunError("cannot write '" + path.string() + "'");
  fmt::print(f,
             "backend,learner,dofs,bases,parameters,distinct_runs,seeds,learned,rate,"
             "wilson_low,wilson_high,rollouts_median\n");
  for (const auto& row : store.query(
           "SELECT DISTINCT backend, learner, dofs, bases, parameters FROM dimensions ORDER BY "
           "backend, learner, length(dofs), dofs, bases")) {
    const CellCount c = count_cell(store, cell_where(row[0], row[1], row[2], row[3]));
    const auto [lo, hi] = wilson_interval(c.learned, c.runs);
    fmt::print(f, "{},{},{},{},{},{},{},{},{},{},{},{}\n", row[0], row[1], row[2], row[3], row[4],
               c.runs, c.seeds, c.learned, c.runs ? static_cast<double>(c.learned) / c.runs : 0.0,
               lo, hi, c.to_success.empty() ? "" : fmt::format("{}", quantile(c.to_success, 0.5)));
  }
  if (std::fclose(f) != 0) throw RunError("cannot write '" + path.string() + "'");
}

std::vector<FigureSpec> DimensionsStudy::figures(const ResultStore&) const {
  return {{"dimensions.png",
           "learned_per_dimension",
           {},
           "section 6: runs that learned against basis functions per learned DOF ([dimensions])"}};
}

void DimensionsStudy::report(const ResultStore& store, ReportWriter& out) const {
  out.line("## Higher-dimensional policies (the seed's section 6)");
  out.line();
  out.line(
      "The learning runs of the [dimensions] group again with p basis functions per learned "
      "DOF (spread evenly in time, every weight starting at the group's θ₀ value) and with "
      "each set of learned DOFs, on every engine with the section's learners and seeds "
      "(default: the group's learners, the suite's seeds), within its max_iterations (default: "
      "the group's budget). Per cell: runs that learned / runs, and the median rollouts to "
      "the first success among them. Runs of one cell with identical results (learned, "
      "iterations, final cost) count once: a learner whose rollouts are noise-free (FD) "
      "repeats one run for every seed, and repeats are not independent trials (\"×k\" "
      "says k seeds gave it). A DOF whose forcing is scaled by |s₀ − g| = 0 (x on the seed "
      "task) has weights that do nothing: they test how a learner copes with parameters that "
      "do not matter. The claim's test (verdicts under \"Findings\"): at the largest p, the "
      "distinct runs of every DOF set pooled learn less than half of the time (for it) or more "
      "(against it), by the one-sided exact binomial test. Data: `csv/dimensions.csv`, "
      "`csv/dimensions_summary.csv`.");
  out.line();
  std::vector<std::string> bases;
  for (const auto& b : store.query("SELECT DISTINCT bases FROM dimensions ORDER BY bases")) {
    bases.push_back(b[0]);
  }
  std::string header = "| engine | learner | learned DOFs (parameters at the largest p) |";
  std::string rule = "|---|---|---|";
  for (const std::string& b : bases) {
    header += fmt::format(" p = {} |", b);
    rule += "---|";
  }
  out.line(header);
  out.line(rule);
  std::vector<std::string> pooled;
  std::vector<Finding> family;
  for (const std::string& b : context_.backends()) {
    report_engine(store, b, bases, out, pooled, family);
  }
  out.line();
  for (const std::string& v : pooled) out.line(v);
  out.line();
  out.claims(std::move(family));
  const FigureSpec fig = figures(store).front();
  out.figure(fig.file, fig.caption);
}

void DimensionsStudy::report_engine(const ResultStore& store, const std::string& b,
                                    const std::vector<std::string>& bases, ReportWriter& out,
                                    std::vector<std::string>& pooled_lines,
                                    std::vector<Finding>& findings) const {
  const std::string largest = bases.empty() ? "0" : bases.back();
  for (const auto& learner_row : store.query(fmt::format(
           "SELECT DISTINCT learner FROM dimensions WHERE backend = '{}' ORDER BY learner", b))) {
    const std::string& learner = learner_row[0];
    for (const auto& dofs_row : store.query(fmt::format(
             "SELECT dofs, max(parameters) FROM dimensions WHERE backend = '{}' AND learner = "
             "'{}' GROUP BY dofs ORDER BY length(dofs), dofs",
             b, learner))) {
      std::string row = fmt::format("| {} | {} | {} ({}) |", b, learner, dofs_row[0], dofs_row[1]);
      for (const std::string& p : bases) {
        const CellCount c = count_cell(store, cell_where(b, learner, dofs_row[0], p));
        if (c.runs == 0) {
          row += " – |";
          continue;
        }
        row += fmt::format(
            " {}/{}{}, {} |", c.learned, c.runs,
            c.runs < c.seeds ? fmt::format(" (×{})", c.seeds / c.runs) : "",
            c.to_success.empty() ? "–" : fmt::format("{:.0f}", quantile(c.to_success, 0.5)));
      }
      out.line(row);
    }
    const CellCount pooled = count_cell(
        store,
        fmt::format("backend = '{}' AND learner = '{}' AND bases = {}", b, learner, largest));
    const auto [lo, hi] = wilson_interval(pooled.learned, pooled.runs);
    pooled_lines.push_back(
        fmt::format("- {}, {}: at p = {}, {}/{} distinct runs learned [Wilson "
                    "{:.2f}, {:.2f}]",
                    b, learner, largest, pooled.learned, pooled.runs, lo, hi));
    const Comparison c = reversed(compare_rate_to(pooled.learned, pooled.runs, 0.5));
    Finding f;
    f.claim = "section 6: \"the methods could not learn higher-dimensional parameters\"";
    f.engine = b;
    f.scope = learner;
    f.test = fmt::format(
        "at p = {} the distinct runs learn less than half of the time (one-sided exact "
        "binomial test)",
        largest);
    f.p_for = pooled.runs > 0 ? c.p_for : std::numeric_limits<double>::quiet_NaN();
    f.p_against = pooled.runs > 0 ? c.p_against : std::numeric_limits<double>::quiet_NaN();
    f.effect = fmt::format("{}/{} distinct runs learned", pooled.learned, pooled.runs);
    f.sample = fmt::format("{} distinct runs", pooled.runs);
    f.to_decide = sample_to_decide(c.needed, "distinct runs", kSingleTestLevel);
    findings.push_back(std::move(f));
  }
}

}  // namespace peglab
