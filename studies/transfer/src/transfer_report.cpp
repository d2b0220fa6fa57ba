// The transfer study's report part: the matrices, the learned policies at the reference
// step (the discretisation gap of what was learned, and the model gap), and the learning
// that differs between engines, with what the refinement study says about it.

#include <fmt/format.h>

#include <map>

#include "peglab/studies/landscape.hpp"
#include "peglab/studies/learning.hpp"
#include "peglab/studies/transfer.hpp"

namespace peglab {
namespace {

std::string percent(int part, int whole) {
  return whole ? fmt::format("{:.0f}% ({}/{})", 100.0 * part / whole, part, whole) : "–";
}

// Of the policies learned on `best`, how many still succeed there at the reference step,
// and of those how many on `worst`: (policies, own, both)
std::tuple<int, int, int> moved(const ResultStore& store, const std::string& group,
                                const std::string& learner, const std::string& best,
                                const std::string& worst) {
  const auto q = store.query(fmt::format(
      "SELECT COUNT(*), COALESCE(SUM(s.success), 0), COALESCE(SUM(s.success * t.success), 0) "
      "FROM transfer s JOIN transfer t ON t.grp = s.grp AND t.learner = s.learner AND "
      "t.seed = s.seed AND t.source_backend = s.source_backend AND t.role = s.role AND "
      "t.target_backend = '{}' WHERE s.grp = '{}' AND s.learner = '{}' AND "
      "s.source_backend = '{}' AND s.target_backend = s.source_backend AND s.role = "
      "'reference'",
      worst, group, learner, best));
  if (q.empty()) return {0, 0, 0};
  return {std::stoi(q[0][0]), std::stoi(q[0][1]), std::stoi(q[0][2])};
}

}  // namespace

std::string TransferStudy::matrix(const ResultStore& store, const std::string& group,
                                  const std::string& role) const {
  const std::vector<std::string>& backends = context_.backends();
  std::vector<std::string> header = {"learned on \\ run on"};
  header.insert(header.end(), backends.begin(), backends.end());
  std::vector<std::vector<std::string>> rows;
  for (const std::string& source : backends) {
    std::vector<std::string> row = {source};
    for (const std::string& target : backends) {
      const auto q = store.query(fmt::format(
          "SELECT COUNT(*), COALESCE(SUM(success), 0) FROM transfer WHERE grp = '{}' AND "
          "source_backend = '{}' AND target_backend = '{}' AND role = '{}'",
          group, source, target, role));
      const int n = std::stoi(q[0][0]), ok = std::stoi(q[0][1]);
      row.push_back(n ? fmt::format("{}/{}", ok, n) : "–");
    }
    rows.push_back(std::move(row));
  }
  return markdown_table(header, rows);
}

void TransferStudy::report(const ResultStore& store, ReportWriter& out) const {
  out.line("## Transfer between engines");
  out.line();
  out.line(
      "Every policy that learned the task on its own engine, run noise-free on every engine (the "
      "row's engine learned it, the column's runs it); each cell is successes / policies. Data: "
      "`csv/transfer.csv`, `csv/transfer_summary.csv`.");
  out.line();
  for (const LearningGroup& g : learning_.groups()) {
    out.line(fmt::format("### Transfer ({}) at the learning step ({} substeps)", g.name,
                         g.base.task->episode().substeps));
    out.line();
    out.text(matrix(store, g.name, "production"));
    out.line();
  }
  const std::vector<FigureSpec> figs = figures(store);
  out.figure(figs.front().file, figs.front().caption);
  if (reference_substeps() > 0) {
    report_reference(store, out);
    if (figs.size() > 1) out.figure(figs[1].file, figs[1].caption);
    report_differences(store, out);
  }
}

void TransferStudy::report_reference(const ResultStore& store, ReportWriter& out) const {
  for (const LearningGroup& g : learning_.groups()) {
    const auto own = store.query(fmt::format(
        "SELECT source_backend, COUNT(*), COALESCE(SUM(success), 0) FROM transfer WHERE grp = "
        "'{}' AND role = 'reference' AND source_backend = target_backend GROUP BY source_backend "
        "ORDER BY source_backend",
        g.name));
    if (own.empty()) continue;
    out.line(
        fmt::format("### Learned policies of group {} ({} substeps) rerun at the reference step",
                    g.name, g.base.task->episode().substeps));
    out.line();
    out.line(
        "Every policy that learned the task on its engine, run noise-free on every engine at "
        "the reference step. On its own engine this is the discretisation gap of what was "
        "learned (learners stop at the first success, so their policies sit on the edge of the "
        "success region); across engines at the reference step, the model gap.");
    out.line();
    out.text(matrix(store, g.name, "reference"));
    out.line();
    for (const auto& row : own) {
      const int n = std::stoi(row[1]), ok = std::stoi(row[2]);
      // of those still succeeding on their own engine at the reference step, how many succeed
      // on each other engine there
      std::string others;
      for (const std::string& target : context_.backends()) {
        if (target == row[0]) continue;
        const auto q = store.query(fmt::format(
            "SELECT COUNT(*), COALESCE(SUM(t.success), 0) FROM transfer t JOIN transfer s ON "
            "s.grp = t.grp AND s.source_backend = t.source_backend AND s.learner = t.learner AND "
            "s.seed = t.seed AND s.role = t.role AND s.target_backend = s.source_backend WHERE "
            "t.grp = '{}' AND t.role = 'reference' AND t.source_backend = '{}' AND "
            "t.target_backend = '{}' AND s.success = 1",
            g.name, row[0], target));
        others += fmt::format("{}{} {}/{}", others.empty() ? "" : ", ", target, q[0][1], q[0][0]);
      }
      out.line(fmt::format(
          "- learned on {}: {}/{} still succeed there at the reference step (discretisation gap "
          "{}){}.",
          row[0], ok, n, percent(n - ok, n),
          others.empty() ? ""
                         : "; of those, on the other engines at the reference step: " + others));
    }
    out.line();
  }
}

// Learning that differs between engines at the experiment's step: does the physics differ
// there, or only the learner's path over each engine's cost surface?
void TransferStudy::report_differences(const ResultStore& store, ReportWriter& out) const {
  const bool grids = context_.find<LandscapeStudy>("landscape") != nullptr;
  std::string differences;
  for (const LearningGroup& g : learning_.groups()) {
    std::map<std::string, std::map<std::string, RunSummary>> by_engine;
    for (const std::string& b : context_.backends()) {
      by_engine[b] = LearningStudy::summaries(store, g.name, b);
    }
    for (const std::string& l : g.learners) {
      std::string rates, best, worst;
      int most = -1, least = 1 << 30;
      for (const std::string& b : context_.backends()) {
        const auto it = by_engine[b].find(l);
        if (it == by_engine[b].end()) continue;
        rates += fmt::format("{}{} {}/{}", rates.empty() ? "" : ", ", b, it->second.learned,
                             it->second.seeds);
        if (it->second.learned > most) most = it->second.learned, best = b;
        if (it->second.learned < least) least = it->second.learned, worst = b;
      }
      if (best.empty() || most - least < 2) continue;  // within a seed: no difference
      std::string evidence;
      int grid_differ = 0;
      if (grids) {
        const Overlap o = overlap(load_value_grid(store, best, "reference"),
                                  load_value_grid(store, worst, "reference"));
        grid_differ = o.either - o.both;
        evidence += fmt::format("success regions of {} and {} at the reference step overlap {}",
                                best, worst, overlap_text(o));
      }
      const auto [n, own, both] = moved(store, g.name, l, best, worst);
      if (n > 0) {
        evidence += fmt::format(
            "{}of the {} policies learned on {}, {} still succeed there at the reference step "
            "and {} of those on {}",
            evidence.empty() ? "" : "; ", n, best, own, both, worst);
      }
      const std::string verdict =
          n > 0 && own == 0
              ? "What was learned on " + best +
                    " does not succeed there at the reference step either: the difference is "
                    "discretisation (a success that exists only at the coarser step)"
          : !grids
              ? std::string("Without the value grid at the reference step this cannot be split")
          : grid_differ <= 1 && 2 * both >= own
              ? "The engines agree, within one grid point, on where the task succeeds once the "
                "step is refined, and what still succeeds on " +
                    best + " succeeds on " + worst +
                    ": the difference is in the learner's path over each engine's cost surface"
              : std::string("The engines disagree at the reference step too: a model difference");
      differences += fmt::format("- group {}, {}: learned on {} — {}. {}.\n", g.name, l, rates,
                                 evidence.empty() ? "no refinement data" : evidence, verdict);
    }
  }
  if (differences.empty()) return;
  out.line("### Learning that differs between engines at the experiment's step");
  out.line();
  out.line(
      "Learners whose success differs by two seeds or more between engines, with what the "
      "refinement study says about it:");
  out.line();
  out.text(differences);
  out.line();
}

}  // namespace peglab
