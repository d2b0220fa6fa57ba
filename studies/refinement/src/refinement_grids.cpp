// The refinement study's report on the value grid at its steps: the discretisation gap
// (an engine at the experiment's step against itself at the reference step) and the model
// gap (engines against each other at the reference step), warning signs, indeterminate
// points.

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "peglab/studies/landscape.hpp"
#include "peglab/studies/refinement.hpp"

namespace peglab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double number(const std::string& text) { return text.empty() ? kNaN : std::stod(text); }

int successes(const ValueGrid& g) {
  int n = 0;
  for (const auto& [at, ok] : g.success) n += ok;
  return n;
}

// "0.950 (3)": the overlap of two grids and, in brackets, the points whose outcome differs
std::string overlap_cell(const ValueGrid& x, const ValueGrid& y) {
  int differ = 0;
  for (const auto& [at, ok] : x.success) {
    const auto it = y.success.find(at);
    differ += it != y.success.end() && it->second != ok;
  }
  const Overlap o = overlap(x, y);
  return o.either ? fmt::format("{:.3f} ({})", o.value(), differ) : fmt::format("– ({})", differ);
}

const char* pair_verdict(const Overlap& op, const Overlap& orf) {
  const double p = op.value(), q = orf.value();
  const int differ_ref = orf.either - orf.both;
  if (std::isnan(p) || std::isnan(q)) return "no estimate";
  if (q < 0.95 && differ_ref > 1) {
    return "they differ at the reference step too: a model difference, unless the reference "
           "step has not converged there either (see the grid ladder and the refined episodes)";
  }
  if (p < 0.95 && q >= 0.95) return "the difference vanishes when dt is refined: discretisation";
  if (q < 0.95) return "they differ by one grid point at the reference step";
  return "they agree at both steps";
}

}  // namespace

void StepRefinementStudy::report_grids(const ResultStore& store, ReportWriter& out) const {
  out.line("### The value grid at both steps");
  out.line();
  out.line(
      "Discretisation gap: 1 − the overlap of an engine's success region at the experiment's "
      "step with its own at the reference step. Model gap: 1 − the overlap of two engines at "
      "the reference step. A difference between engines at the experiment's step that is "
      "gone at the reference step was discretisation.");
  out.line();
  out.line(
      fmt::format("| engine | successes at {} | at {} | own overlap (1 − discretisation gap) |",
                  production_substeps(), reference_substeps_));
  out.line("|---|---|---|---|");
  for (const std::string& b : context_.backends()) {
    const ValueGrid production = load_value_grid(store, b, "production");
    const ValueGrid reference = load_value_grid(store, b, "reference");
    out.line(fmt::format("| {} | {} | {} | {} |", b, successes(production), successes(reference),
                         overlap_text(overlap(production, reference))));
  }
  out.line();
}

// The value grid at every step of its ladder: each engine against its own finest, and every
// pair of engines at the same step
void StepRefinementStudy::report_grid_ladder(const ResultStore& store, ReportWriter& out) const {
  const std::vector<std::string>& backends = context_.backends();
  std::vector<int> steps = landscape_substeps_;
  steps.push_back(production_substeps());
  std::sort(steps.begin(), steps.end());
  const int finest = steps.back();
  out.line(fmt::format(
      "The value grid at every step of its ladder: each engine's success region against "
      "its own at {} substeps, and every pair of engines at the same step (Jaccard "
      "overlap; in brackets the grid points whose outcome differs):",
      finest));
  out.line();
  std::string header = "| substeps | dt [s] |", rule = "|---|---|";
  for (const std::string& b : backends) {
    header += fmt::format(" {} vs own {} |", b, finest);
    rule += "---|";
  }
  for (std::size_t a = 0; a < backends.size(); ++a) {
    for (std::size_t c = a + 1; c < backends.size(); ++c) {
      header += fmt::format(" {} / {} |", backends[a], backends[c]);
      rule += "---|";
    }
  }
  out.line(header);
  out.line(rule);
  std::map<std::string, ValueGrid> at_finest;
  for (const std::string& b : backends) at_finest[b] = load_value_grid(store, b, "", finest);
  const double period = base_.task->episode().control_period;
  for (const int n : steps) {
    std::map<std::string, ValueGrid> here;
    for (const std::string& b : backends) here[b] = load_value_grid(store, b, "", n);
    std::string row = fmt::format("| {}{} | {:.4g} |", n,
                                  n == production_substeps() ? " (experiment)" : "", period / n);
    for (const std::string& b : backends) {
      row += fmt::format(" {} |", overlap_cell(here[b], at_finest[b]));
    }
    for (std::size_t a = 0; a < backends.size(); ++a) {
      for (std::size_t c = a + 1; c < backends.size(); ++c) {
        row += fmt::format(" {} |", overlap_cell(here[backends[a]], here[backends[c]]));
      }
    }
    out.line(row);
  }
  out.line();
}

void StepRefinementStudy::report_grid_pairs(const ResultStore& store, ReportWriter& out) const {
  const std::vector<std::string>& backends = context_.backends();
  out.line(fmt::format("| engines | overlap at {} substeps | at {} (1 − model gap) | verdict |",
                       production_substeps(), reference_substeps_));
  out.line("|---|---|---|---|");
  for (std::size_t a = 0; a < backends.size(); ++a) {
    for (std::size_t c = a + 1; c < backends.size(); ++c) {
      const Overlap op = overlap(load_value_grid(store, backends[a], "production"),
                                 load_value_grid(store, backends[c], "production"));
      const Overlap orf = overlap(load_value_grid(store, backends[a], "reference"),
                                  load_value_grid(store, backends[c], "reference"));
      out.line(fmt::format("| {} / {} | {} | {} | {} |", backends[a], backends[c], overlap_text(op),
                           overlap_text(orf), pair_verdict(op, orf)));
    }
  }
  out.line();
}

// How far the controlled body moves in one physics step at its fastest contact, against
// the task's clearance, and the deepest penetration seen
void StepRefinementStudy::report_warnings(const ResultStore& store, ReportWriter& out) const {
  const EpisodeSpec& ep = base_.task->episode();
  out.line(
      "Warning signs per engine over the value grid: how far the controlled body moves in one "
      "physics step at its fastest contact (impact speed × dt), against the task's clearance, "
      "and the deepest penetration seen:");
  out.line();
  out.line(
      "| engine | step | largest impact speed × dt | of the clearance | deepest penetration |");
  out.line("|---|---|---|---|---|");
  for (const std::string& b : context_.backends()) {
    for (const char* role : {"production", "reference"}) {
      const auto q = store.query(fmt::format(
          "SELECT substeps, MAX(impact_speed), MAX(max_penetration) FROM landscape WHERE "
          "backend = '{}' AND role = '{}'",
          b, role));
      if (q.empty() || q[0][0].empty()) continue;
      const int n = std::stoi(q[0][0]);
      const double travel = number(q[0][1]) * ep.control_period / n;
      out.line(fmt::format(
          "| {} | {} substeps | {:.3g} m | {} | {:.3g} m |", b, n, travel,
          ep.clearance > 0 ? fmt::format("{:.0f}%", 100 * travel / ep.clearance) : std::string("–"),
          number(q[0][2])));
    }
  }
  out.line();
}

void StepRefinementStudy::report_probes(const ResultStore& store, ReportWriter& out) const {
  const auto probed = store.query(
      "SELECT backend, COUNT(*), COALESCE(SUM(indeterminate), 0) FROM probes GROUP BY backend "
      "ORDER BY backend");
  if (probed.empty()) return;
  out.line(fmt::format(
      "Indeterminate grid points: points whose outcome at the reference step differs from a "
      "neighbour's, another engine's or their own at the experiment's step were rerun {} "
      "times at the reference step from starts perturbed by {:g}; those whose reruns did not "
      "all end the same way are indeterminate (marked × in Figs. 2-4).",
      probe_samples_, settings_.perturbation));
  out.line();
  for (const auto& row : probed) {
    std::string list;
    for (const auto& p : store.query(fmt::format(
             "SELECT theta_y, theta_theta, successes, samples FROM probes WHERE backend = "
             "'{}' AND indeterminate = 1 ORDER BY theta_y, theta_theta LIMIT 12",
             row[0]))) {
      list += fmt::format("{}({}, {}) {}/{}", list.empty() ? "" : ", ", p[0], p[1], p[2], p[3]);
    }
    out.line(fmt::format("- {}: {} probed, {} indeterminate{}", row[0], row[1], row[2],
                         list.empty() ? "" : ": " + list + (std::stoi(row[2]) > 12 ? ", …" : "")));
  }
  out.line();
}

}  // namespace peglab
