#include "peglab/experiments/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>

#include "peglab/core/disturbance.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/experiments/robustness.hpp"

namespace peglab {
namespace {

// The seed report's task: its claims are checked on the groups that run it
constexpr const char* kSeedTask = "peg_insertion";

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double number(const std::string& text) { return text.empty() ? kNaN : std::stod(text); }

// Quantile with linear interpolation (numpy's default) of a non-empty sample.
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = static_cast<std::size_t>(std::ceil(pos));
  if (lo == hi || v[lo] == v[hi]) return v[lo];  // also keeps inf (a diverged run) from NaN
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct RunSummary {
  int seeds = 0;
  int learned = 0;
  std::vector<double> rollouts;     // of the learned runs
  std::vector<double> final_costs;  // every run
};

std::string median_iqr(const std::vector<double>& v) {
  if (v.empty()) return "–";
  return fmt::format("{:.0f} [{:.0f}, {:.0f}]", quantile(v, 0.5), quantile(v, 0.25),
                     quantile(v, 0.75));
}

// learner -> summary, for one group and backend
std::map<std::string, RunSummary> summaries(const ResultStore& store, const std::string& group,
                                            const std::string& backend) {
  std::map<std::string, RunSummary> out;
  for (const auto& row : store.query(
           fmt::format("SELECT learner, learned, rollouts_to_success, final_noise_free_cost FROM "
                       "learning_runs WHERE grp = '{}' AND backend = '{}' ORDER BY learner, seed",
                       group, backend))) {
    RunSummary& s = out[row[0]];
    ++s.seeds;
    if (row[1] == "1") {
      ++s.learned;
      s.rollouts.push_back(number(row[2]));
    }
    s.final_costs.push_back(number(row[3]));
  }
  return out;
}

// Median over seeds of the noise-free cost after at most `budget` rollouts (a run that
// stopped earlier, having learned, keeps its final cost).
double median_cost_at(const ResultStore& store, const std::string& group,
                      const std::string& backend, const std::string& learner, long budget) {
  std::map<std::string, double> cost_by_seed;
  for (const auto& row : store.query(fmt::format(
           "SELECT seed, rollouts, noise_free_cost FROM learning_iterations WHERE grp = '{}' AND "
           "backend = '{}' AND learner = '{}' ORDER BY seed, iteration",
           group, backend, learner))) {
    if (std::stol(row[1]) <= budget) cost_by_seed[row[0]] = number(row[2]);
  }
  std::vector<double> costs;
  for (const auto& [seed, cost] : cost_by_seed) costs.push_back(cost);
  return costs.empty() ? kNaN : quantile(costs, 0.5);
}

// A learner's rank score: more seeds learned first, then fewer rollouts to success.
std::pair<double, double> rank_key(const RunSummary& s) {
  const double rate = s.seeds ? static_cast<double>(s.learned) / s.seeds : 0.0;
  const double median =
      s.rollouts.empty() ? std::numeric_limits<double>::infinity() : quantile(s.rollouts, 0.5);
  return {-rate, median};
}

std::string rate_text(const RunSummary& s) { return fmt::format("{}/{}", s.learned, s.seeds); }

struct Grid {
  std::vector<double> ys, thetas;
  std::map<std::pair<double, double>, double> cost;
  std::map<std::pair<double, double>, bool> success;
};

Grid load_grid(const ResultStore& store, const std::string& backend,
               const std::string& role = "production", int substeps = 0) {
  Grid g;
  const std::string which =
      substeps > 0 ? fmt::format("substeps = {}", substeps) : fmt::format("role = '{}'", role);
  for (const auto& row : store.query(fmt::format(
           "SELECT theta_y, theta_theta, cost, success FROM landscape WHERE backend = '{}' AND {}",
           backend, which))) {
    const double y = number(row[0]), t = number(row[1]);
    g.cost[{y, t}] = number(row[2]);
    g.success[{y, t}] = row[3] == "1";
    if (std::find(g.ys.begin(), g.ys.end(), y) == g.ys.end()) g.ys.push_back(y);
    if (std::find(g.thetas.begin(), g.thetas.end(), t) == g.thetas.end()) g.thetas.push_back(t);
  }
  std::sort(g.ys.begin(), g.ys.end());
  std::sort(g.thetas.begin(), g.thetas.end());
  return g;
}

std::size_t nearest(const std::vector<double>& axis, double v) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < axis.size(); ++i) {
    if (std::abs(axis[i] - v) < std::abs(axis[best] - v)) best = i;
  }
  return best;
}

// -grad V at the grid node nearest (y, t), by central differences (one-sided at edges)
std::optional<std::pair<double, double>> downhill(const Grid& g, double y, double t) {
  if (g.ys.size() < 2 || g.thetas.size() < 2) return std::nullopt;
  const std::size_t i = nearest(g.ys, y), j = nearest(g.thetas, t);
  auto v = [&](std::size_t a, std::size_t b) { return g.cost.at({g.ys[a], g.thetas[b]}); };
  const std::size_t i0 = i == 0 ? 0 : i - 1, i1 = std::min(i + 1, g.ys.size() - 1);
  const std::size_t j0 = j == 0 ? 0 : j - 1, j1 = std::min(j + 1, g.thetas.size() - 1);
  const double dy = (v(i1, j) - v(i0, j)) / (g.ys[i1] - g.ys[i0]);
  const double dt = (v(i, j1) - v(i, j0)) / (g.thetas[j1] - g.thetas[j0]);
  if (!std::isfinite(dy) || !std::isfinite(dt)) return std::nullopt;  // a diverged neighbour
  return std::make_pair(-dy, -dt);
}

struct ArrowStats {
  int steep = 0, steep_down = 0, flat = 0, flat_down = 0, zero = 0;
  double down_fraction() const {
    const int n = steep + flat;
    return n ? static_cast<double>(steep_down + flat_down) / n : kNaN;
  }
};

std::map<std::string, ArrowStats> arrow_stats(const ResultStore& store, const Grid& grid,
                                              const std::string& backend) {
  struct Arrow {
    std::string learner;
    double y, t, sy, st;
  };
  std::vector<Arrow> arrows;
  for (const auto& row : store.query(fmt::format(
           "SELECT learner, theta_y, theta_theta, step_y, step_theta FROM arrows WHERE backend = "
           "'{}'",
           backend))) {
    arrows.push_back({row[0], number(row[1]), number(row[2]), number(row[3]), number(row[4])});
  }
  // steep vs flat: the landscape slope at the root against the median slope of all roots
  std::vector<double> slopes;
  for (const Arrow& a : arrows) {
    if (auto d = downhill(grid, a.y, a.t)) slopes.push_back(std::hypot(d->first, d->second));
  }
  const double median_slope = slopes.empty() ? 0.0 : quantile(slopes, 0.5);
  std::map<std::string, ArrowStats> out;
  for (const Arrow& a : arrows) {
    ArrowStats& s = out[a.learner];
    const auto d = downhill(grid, a.y, a.t);
    if (!d || (a.sy == 0.0 && a.st == 0.0) || !std::isfinite(a.sy) || !std::isfinite(a.st)) {
      ++s.zero;
      continue;
    }
    const bool down = a.sy * d->first + a.st * d->second > 0.0;
    if (std::hypot(d->first, d->second) >= median_slope) {
      ++s.steep;
      s.steep_down += down;
    } else {
      ++s.flat;
      s.flat_down += down;
    }
  }
  return out;
}

std::string percent(int part, int whole) {
  return whole ? fmt::format("{:.0f}% ({}/{})", 100.0 * part / whole, part, whole) : "–";
}

// The transfer matrix of a group at one step role ("production" or "reference").
std::string transfer_matrix(const ResultStore& store, const std::string& group,
                            const std::vector<std::string>& backends, const std::string& role) {
  std::string out = "| learned on \\ run on |";
  std::string rule = "|---|";
  for (const std::string& b : backends) {
    out += " " + b + " |";
    rule += "---|";
  }
  out += "\n" + rule + "\n";
  for (const std::string& source : backends) {
    std::string row = "| " + source + " |";
    for (const std::string& target : backends) {
      const auto q = store.query(fmt::format(
          "SELECT COUNT(*), COALESCE(SUM(success), 0) FROM transfer WHERE grp = '{}' AND "
          "source_backend = '{}' AND target_backend = '{}' AND role = '{}'",
          group, source, target, role));
      const int n = std::stoi(q[0][0]), ok = std::stoi(q[0][1]);
      row += n ? fmt::format(" {}/{} |", ok, n) : " – |";
    }
    out += row + "\n";
  }
  return out;
}

struct Overlap {
  int both = 0, either = 0;
  double value() const { return either ? static_cast<double>(both) / either : kNaN; }
};

// Jaccard overlap of two success sets over the points both grids hold.
Overlap overlap(const Grid& a, const Grid& b) {
  Overlap o;
  for (const auto& [at, ok] : a.success) {
    const auto it = b.success.find(at);
    if (it == b.success.end()) continue;
    o.both += ok && it->second;
    o.either += ok || it->second;
  }
  return o;
}

std::string overlap_text(const Overlap& o) {
  return o.either ? fmt::format("{:.2f} ({}/{})", o.value(), o.both, o.either) : "– (no success)";
}

struct Claim {
  std::string group, engine, claim, verdict, numbers;
};

int substeps_of(const ReportInputs& in, const std::string& group) {
  for (const ReportGroup& g : in.groups) {
    if (g.name == group) return g.substeps;
  }
  return 0;
}

// Which conclusions survive a change of the physics step: for groups that learn from the
// same experiment file with the same policy at different steps, each claim checked in
// both, side by side.
std::string claims_across_steps(const ReportInputs& in, const std::vector<Claim>& claims) {
  std::string out;
  for (std::size_t a = 0; a < in.groups.size(); ++a) {
    for (std::size_t b = a + 1; b < in.groups.size(); ++b) {
      const ReportGroup& ga = in.groups[a];
      const ReportGroup& gb = in.groups[b];
      if (ga.experiment_path != gb.experiment_path || ga.policy != gb.policy ||
          ga.substeps == gb.substeps) {
        continue;
      }
      std::string rows;
      int same = 0, differ = 0;
      for (const Claim& ca : claims) {
        if (ca.group != ga.name) continue;
        for (const Claim& cb : claims) {
          if (cb.group != gb.name || cb.engine != ca.engine || cb.claim != ca.claim) continue;
          const bool kept = ca.verdict == cb.verdict;
          (kept ? same : differ) += 1;
          rows +=
              fmt::format("| {} | {} | {} | {} | {} |\n", ca.engine, ca.claim, ca.verdict,
                          cb.verdict, kept ? "same at both steps" : "depends on the physics step");
        }
      }
      if (rows.empty()) continue;
      out += fmt::format(
          "Which of these conclusions survive a change of the physics step: group `{}` ({} "
          "substeps, dt {:.3g} s) against group `{}` ({} substeps, dt {:.3g} s), same experiment "
          "file; {} verdict(s) the same at both steps, {} that depend on the step.\n\n",
          ga.name, ga.substeps, in.refinement.control_period / std::max(1, ga.substeps), gb.name,
          gb.substeps, in.refinement.control_period / std::max(1, gb.substeps), same, differ);
      out += fmt::format("| engine | claim | {} ({}) | {} ({}) | |\n|---|---|---|---|---|\n",
                         ga.name, ga.substeps, gb.name, gb.substeps);
      out += rows + "\n";
    }
  }
  return out;
}
// "Discretisation": what the suite's refinement study found (refine.hpp defines the
// terms). The gap between two engines at the experiment's step splits into the
// discretisation gap (each engine at that step against itself at the reference step) and
// the model gap (the engines against each other at the reference step).
std::string discretisation_section(const ResultStore& store, const ReportInputs& in) {
  const ReportRefinement& f = in.refinement;
  std::string r;
  auto line = [&](const std::string& text = "") { r += text + "\n"; };
  const double dt_p = f.control_period / f.production_substeps;
  const double dt_r = f.control_period / f.reference_substeps;
  line("## Discretisation: what changes with the physics step");
  line();
  line(fmt::format(
      "Each engine integrates the same control inputs with its own physics step dt = control "
      "period / substeps; a result that changes when dt is refined is a property of the "
      "discretisation, not of the engine. Experiment step: {} substeps (dt {:.4g} s); "
      "reference step: {} substeps (dt {:.4g} s); refinement ladder {}; tolerance {:g} "
      "(largest pose distance over the episode from the engine's finest run); start "
      "perturbations {:g} with {} reruns per step. Data: `csv/refinement.csv`, "
      "`csv/refinement_pairs.csv`, `csv/probes.csv`; `peglab refine` reruns any point.",
      f.production_substeps, dt_p, f.reference_substeps, dt_r,
      [&] {
        std::string t;
        for (int n : f.ladder) t += (t.empty() ? "" : ", ") + std::to_string(n);
        return t;
      }(),
      f.tolerance, f.perturbation, f.samples));
  line();

  // refined points
  std::map<std::string, std::vector<int>> converged_at;       // engine -> converged substeps
  std::map<std::string, std::vector<std::string>> unsettled;  // engine -> points
  if (f.points > 0) {
    line("### Refined episodes");
    line();
    line(
        "Per point θ and engine: the verdict, the converged step (the coarsest from which every "
        "finer step ends the same way within the tolerance), the observed order of convergence, "
        "the outcome at the experiment's step and at the finest, and the deviation from the "
        "finest at the experiment's step.");
    line();
    line(
        "| θ | engine | verdict | converged at | order | outcome at experiment step | outcome "
        "at finest | deviation at experiment step |");
    line("|---|---|---|---|---|---|---|---|");
    for (const auto& row : store.query(fmt::format(
             "SELECT f.theta, f.backend, f.verdict, f.converged_substeps, f.engine_order, "
             "(SELECT outcome FROM refinement p WHERE p.point = f.point AND p.backend = f.backend "
             "AND p.substeps = {}), f.outcome, (SELECT deviation FROM refinement p WHERE p.point "
             "= f.point AND p.backend = f.backend AND p.substeps = {}), f.reason, f.point FROM "
             "refinement f WHERE f.substeps = (SELECT MAX(substeps) FROM refinement) ORDER BY "
             "f.point, f.backend",
             f.production_substeps, f.production_substeps))) {
      std::string theta = row[0];
      std::replace(theta.begin(), theta.end(), ';', ',');
      theta = "(" + theta + ")";
      const std::string at = row[3] == "0" ? "–" : row[3];
      if (row[2] == "converged") converged_at[row[1]].push_back(std::stoi(row[3]));
      if (row[2] == "not converged") unsettled[row[1]].push_back(theta);
      const double order = number(row[4]);
      line(fmt::format("| {} | {} | {}{} | {} | {} | {} | {} | {} |", theta, row[1], row[2],
                       row[2] == "converged" ? "" : " (" + row[8] + ")", at,
                       std::isnan(order) ? "–" : fmt::format("{:.2f}", order),
                       row[5].empty() ? "–" : row[5], row[6],
                       row[7].empty() ? "–" : fmt::format("{:.3g}", number(row[7]))));
    }
    line();
    line(
        "Largest difference between engines over the episode [m, rad] and whether their outcomes "
        "agree, at the experiment's step and at the finest:");
    line();
    line("| θ | engines | at experiment step | at finest |");
    line("|---|---|---|---|");
    for (const auto& row : store.query(fmt::format(
             "SELECT (SELECT theta FROM refinement WHERE point = a.point LIMIT 1), a.backend_a, "
             "a.backend_b, a.distance, a.same_outcome, b.distance, b.same_outcome FROM "
             "refinement_pairs a JOIN refinement_pairs b ON a.point = b.point AND a.backend_a = "
             "b.backend_a AND a.backend_b = b.backend_b AND b.substeps = (SELECT MAX(substeps) "
             "FROM refinement_pairs) WHERE a.substeps = {} ORDER BY a.point, a.backend_a, "
             "a.backend_b",
             f.production_substeps))) {
      auto cell = [](const std::string& d, const std::string& same) {
        return fmt::format("{:.3g} ({})", number(d), same == "1" ? "same outcome" : "differ");
      };
      std::string theta = row[0];
      std::replace(theta.begin(), theta.end(), ';', ',');
      line(fmt::format("| ({}) | {} / {} | {} | {} |", theta, row[1], row[2], cell(row[3], row[4]),
                       cell(row[5], row[6])));
    }
    line();
    line("Each engine's converged step, over the points whose outcome is determinate:");
    line();
    for (const std::string& b : in.backends) {
      const auto& c = converged_at[b];
      const int worst = c.empty() ? 0 : *std::max_element(c.begin(), c.end());
      std::string text = c.empty() ? "no point converged within the ladder"
                                   : fmt::format(
                                         "{} substeps (dt {:.4g} s) serve all {} converged "
                                         "point(s)",
                                         worst, f.control_period / worst, c.size());
      if (!unsettled[b].empty()) {
        std::string list;
        for (const std::string& p : unsettled[b]) list += (list.empty() ? "" : ", ") + p;
        text += "; not converged within the ladder at " + list;
      }
      if (!c.empty()) {
        text += worst <= f.production_substeps ? "; the experiment's step is converged on them"
                                               : "; the experiment's step is coarser than that";
      }
      line(fmt::format("- {}: {}.", b, text));
    }
    line();
  }

  // landscapes at both steps
  std::map<std::string, Grid> production, reference;
  for (const std::string& b : in.backends) {
    production[b] = load_grid(store, b, "production");
    reference[b] = load_grid(store, b, "reference");
  }
  const bool grids =
      in.landscape && !reference.empty() && !reference.begin()->second.success.empty();
  if (grids) {
    line("### The value grid at both steps");
    line();
    line(
        "Discretisation gap: 1 − the overlap of an engine's success region at the experiment's "
        "step with its own at the reference step. Model gap: 1 − the overlap of two engines at "
        "the reference step. A difference between engines at the experiment's step that is "
        "gone at the reference step was discretisation.");
    line();
    line(fmt::format("| engine | successes at {} | at {} | own overlap (1 − discretisation gap) |",
                     f.production_substeps, f.reference_substeps));
    line("|---|---|---|---|");
    for (const std::string& b : in.backends) {
      int np = 0, nr = 0;
      for (const auto& [at, ok] : production[b].success) np += ok;
      for (const auto& [at, ok] : reference[b].success) nr += ok;
      line(fmt::format("| {} | {} | {} | {} |", b, np, nr,
                       overlap_text(overlap(production[b], reference[b]))));
    }
    line();
    if (f.landscape_substeps.size() > 2) {
      // the value grid at every step: each engine against its own finest, and the pairs
      const int finest = f.landscape_substeps.back();
      std::map<std::string, Grid> at_finest;
      for (const std::string& b : in.backends) at_finest[b] = load_grid(store, b, "", finest);
      line(fmt::format(
          "The value grid at every step of its ladder: each engine's success region against "
          "its own at {} substeps, and every pair of engines at the same step (Jaccard "
          "overlap; in brackets the grid points whose outcome differs):",
          finest));
      line();
      std::string header = "| substeps | dt [s] |", rule = "|---|---|";
      for (const std::string& b : in.backends) {
        header += fmt::format(" {} vs own {} |", b, finest);
        rule += "---|";
      }
      for (std::size_t a = 0; a < in.backends.size(); ++a) {
        for (std::size_t c = a + 1; c < in.backends.size(); ++c) {
          header += fmt::format(" {} / {} |", in.backends[a], in.backends[c]);
          rule += "---|";
        }
      }
      line(header);
      line(rule);
      for (const int n : f.landscape_substeps) {
        std::map<std::string, Grid> here;
        for (const std::string& b : in.backends) here[b] = load_grid(store, b, "", n);
        auto cell = [](const Grid& x, const Grid& y) {
          int differ = 0;
          for (const auto& [at, ok] : x.success) {
            const auto it = y.success.find(at);
            differ += it != y.success.end() && it->second != ok;
          }
          const Overlap o = overlap(x, y);
          return o.either ? fmt::format("{:.3f} ({})", o.value(), differ)
                          : fmt::format("– ({})", differ);
        };
        std::string row =
            fmt::format("| {}{} | {:.4g} |", n, n == f.production_substeps ? " (experiment)" : "",
                        f.control_period / n);
        // fmt, not " " + std::string: GCC 12 warns (-Wrestrict) on a literal + string
        for (const std::string& b : in.backends)
          row += fmt::format(" {} |", cell(here[b], at_finest[b]));
        for (std::size_t a = 0; a < in.backends.size(); ++a) {
          for (std::size_t c = a + 1; c < in.backends.size(); ++c) {
            row += fmt::format(" {} |", cell(here[in.backends[a]], here[in.backends[c]]));
          }
        }
        line(row);
      }
      line();
    }
    line(fmt::format("| engines | overlap at {} substeps | at {} (1 − model gap) | verdict |",
                     f.production_substeps, f.reference_substeps));
    line("|---|---|---|---|");
    for (std::size_t a = 0; a < in.backends.size(); ++a) {
      for (std::size_t c = a + 1; c < in.backends.size(); ++c) {
        const std::string& ea = in.backends[a];
        const std::string& ec = in.backends[c];
        const Overlap op = overlap(production[ea], production[ec]);
        const Overlap orf = overlap(reference[ea], reference[ec]);
        const double p = op.value(), q = orf.value();
        const int differ_ref = orf.either - orf.both;
        const char* verdict =
            std::isnan(p) || std::isnan(q) ? "no estimate"
            : q < 0.95 && differ_ref > 1
                ? "they differ at the reference step too: a model difference, unless the "
                  "reference step has not converged there either (see the grid ladder and "
                  "the refined episodes)"
            : p < 0.95 && q >= 0.95 ? "the difference vanishes when dt is refined: discretisation"
            : q < 0.95              ? "they differ by one grid point at the reference step"
                                    : "they agree at both steps";
        line(fmt::format("| {} / {} | {} | {} | {} |", ea, ec, overlap_text(op), overlap_text(orf),
                         verdict));
      }
    }
    line();

    // warning signs
    line(
        fmt::format("Warning signs per engine over the value grid: how far the controlled body "
                    "('{}') moves in one physics step at its fastest contact (impact speed × "
                    "dt), against the task's clearance, and the deepest penetration seen:",
                    in.landscape_body));
    line();
    line("| engine | step | largest impact speed × dt | of the clearance | deepest penetration |");
    line("|---|---|---|---|---|");
    for (const std::string& b : in.backends) {
      for (const char* role : {"production", "reference"}) {
        const auto q = store.query(fmt::format(
            "SELECT substeps, MAX(impact_speed), MAX(max_penetration) FROM landscape WHERE "
            "backend = '{}' AND role = '{}'",
            b, role));
        if (q.empty() || q[0][0].empty()) continue;
        const int n = std::stoi(q[0][0]);
        const double travel = number(q[0][1]) * f.control_period / n;
        line(fmt::format(
            "| {} | {} substeps | {:.3g} m | {} | {:.3g} m |", b, n, travel,
            f.clearance > 0 ? fmt::format("{:.0f}%", 100 * travel / f.clearance) : std::string("–"),
            number(q[0][2])));
      }
    }
    line();

    // indeterminate points
    const auto probed = store.query(
        "SELECT backend, COUNT(*), COALESCE(SUM(indeterminate), 0) FROM probes GROUP BY backend "
        "ORDER BY backend");
    if (!probed.empty()) {
      line(fmt::format(
          "Indeterminate grid points: points whose outcome at the reference step differs from a "
          "neighbour's, another engine's or their own at the experiment's step were rerun {} "
          "times at the reference step from starts perturbed by {:g}; those whose reruns did not "
          "all end the same way are indeterminate (marked × in Figs. 2-4).",
          f.probe_samples, f.perturbation));
      line();
      for (const auto& row : probed) {
        std::string list;
        for (const auto& p : store.query(fmt::format(
                 "SELECT theta_y, theta_theta, successes, samples FROM probes WHERE backend = "
                 "'{}' AND indeterminate = 1 ORDER BY theta_y, theta_theta LIMIT 12",
                 row[0]))) {
          list += fmt::format("{}({}, {}) {}/{}", list.empty() ? "" : ", ", p[0], p[1], p[2], p[3]);
        }
        line(fmt::format("- {}: {} probed, {} indeterminate{}", row[0], row[1], row[2],
                         list.empty() ? "" : ": " + list + (std::stoi(row[2]) > 12 ? ", …" : "")));
      }
      line();
    }
  }

  // learning that differs between engines at the experiment's step: does the physics
  // differ there, or only the learner's path over each engine's cost surface?
  std::string differences;
  for (const ReportGroup& g : in.groups) {
    std::map<std::string, std::map<std::string, RunSummary>> by_engine;
    for (const std::string& b : in.backends) by_engine[b] = summaries(store, g.name, b);
    for (const std::string& l : g.learners) {
      std::string rates;
      int most = -1, least = 1 << 30;
      std::string best, worst;
      for (const std::string& b : in.backends) {
        const auto it = by_engine[b].find(l);
        if (it == by_engine[b].end()) continue;
        rates += fmt::format("{}{} {}", rates.empty() ? "" : ", ", b, rate_text(it->second));
        if (it->second.learned > most) most = it->second.learned, best = b;
        if (it->second.learned < least) least = it->second.learned, worst = b;
      }
      if (best.empty() || most - least < 2) continue;  // within a seed: no difference
      std::string evidence;
      int grid_differ = 0;
      if (grids) {
        const Overlap o = overlap(reference[best], reference[worst]);
        grid_differ = o.either - o.both;
        evidence += fmt::format("success regions of {} and {} at the reference step overlap {}",
                                best, worst, overlap_text(o));
      }
      // the policies learned on `best`: how many still succeed there at the reference step,
      // and of those, how many on `worst`
      const auto moved = store.query(fmt::format(
          "SELECT COUNT(*), COALESCE(SUM(s.success), 0), COALESCE(SUM(s.success * t.success), 0) "
          "FROM transfer s JOIN transfer t ON t.grp = s.grp AND t.learner = s.learner AND "
          "t.seed = s.seed AND t.source_backend = s.source_backend AND t.role = s.role AND "
          "t.target_backend = '{}' WHERE s.grp = '{}' AND s.learner = '{}' AND "
          "s.source_backend = '{}' AND s.target_backend = s.source_backend AND s.role = "
          "'reference'",
          worst, g.name, l, best));
      const int n = moved.empty() ? 0 : std::stoi(moved[0][0]);
      const int own = moved.empty() ? 0 : std::stoi(moved[0][1]);
      const int both = moved.empty() ? 0 : std::stoi(moved[0][2]);
      if (n > 0) {
        evidence += fmt::format(
            "{}of the {} policies learned on {}, {} still succeed there at the reference step "
            "and {} of those on {}",
            evidence.empty() ? "" : "; ", n, best, own, both, worst);
      }
      std::string verdict;
      if (n > 0 && own == 0) {
        verdict = "What was learned on " + best +
                  " does not succeed there at the reference step either: the difference is "
                  "discretisation (a success that exists only at the coarser step)";
      } else if (!grids) {
        verdict = "Without the value grid at the reference step this cannot be split";
      } else if (grid_differ <= 1 && 2 * both >= own) {
        verdict =
            "The engines agree, within one grid point, on where the task succeeds once the "
            "step is refined, and what still succeeds on " +
            best + " succeeds on " + worst +
            ": the difference is in the learner's path over each engine's cost surface";
      } else {
        verdict = "The engines disagree at the reference step too: a model difference";
      }
      differences += fmt::format("- group {}, {}: learned on {} — {}. {}.\n", g.name, l, rates,
                                 evidence.empty() ? "no refinement data" : evidence, verdict);
    }
  }
  if (!differences.empty()) {
    line("### Learning that differs between engines at the experiment's step");
    line();
    line(
        "Learners whose success differs by two seeds or more between engines, with what the "
        "refinement study says about it:");
    line();
    r += differences;
    line();
  }

  // learned policies at the reference step
  for (const ReportGroup& g : in.groups) {
    const auto own = store.query(fmt::format(
        "SELECT source_backend, COUNT(*), COALESCE(SUM(success), 0) FROM transfer WHERE grp = "
        "'{}' AND role = 'reference' AND source_backend = target_backend GROUP BY source_backend "
        "ORDER BY source_backend",
        g.name));
    if (own.empty()) continue;
    line(fmt::format("### Learned policies of group {} ({} substeps) rerun at the reference step",
                     g.name, g.substeps));
    line();
    line(
        "Every policy that learned the task on its engine, run noise-free on every engine at "
        "the reference step. On its own engine this is the discretisation gap of what was "
        "learned (learners stop at the first success, so their policies sit on the edge of the "
        "success region); across engines at the reference step, the model gap.");
    line();
    r += transfer_matrix(store, g.name, in.backends, "reference");
    line();
    for (const auto& row : own) {
      const int n = std::stoi(row[1]), ok = std::stoi(row[2]);
      // of those still succeeding on their own engine at the reference step, how many succeed
      // on each other engine there
      std::string others;
      for (const std::string& target : in.backends) {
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
      line(fmt::format(
          "- learned on {}: {}/{} still succeed there at the reference step (discretisation gap "
          "{}){}.",
          row[0], ok, n, percent(n - ok, n),
          others.empty() ? ""
                         : "; of those, on the other engines at the reference step: " + others));
    }
    line();
  }
  return r;
}

}  // namespace

std::string disturbance_rows_query(const std::string& table) {
  return fmt::format(
      "SELECT d.*, (SELECT min(o.seed) FROM learning_runs s JOIN learning_runs o ON o.grp = "
      "s.grp AND o.backend = s.backend AND o.learner = s.learner AND o.theta = s.theta WHERE "
      "s.grp = d.grp AND s.backend = d.backend AND s.learner = d.learner AND s.seed = d.seed) "
      "AS same_policy_as FROM {} d",
      table);
}

void write_report(const ResultStore& store, const ReportInputs& in, const std::string& path) {
  std::string r;
  auto line = [&](const std::string& text = "") { r += text + "\n"; };

  line("# peglab suite report");
  line();
  if (!in.description.empty()) line(in.description);
  line();
  std::string seeds;
  for (std::uint64_t s : in.seeds) seeds += fmt::format("{}{}", seeds.empty() ? "" : ", ", s);
  std::string backends;
  for (const std::string& b : in.backends) backends += (backends.empty() ? "" : ", ") + b;
  line(fmt::format("- suite file: `{}`", in.suite_path));
  line(fmt::format("- engines: {}; seeds: {}", backends, seeds));
  if (in.plugins.empty()) {
    line("- plugins: none (built-in tasks, policies, learners and engines only)");
  } else {
    for (const auto& [plugin_path, sha256] : in.plugins) {
      line(fmt::format("- plugin: `{}`, SHA-256 `{}`", plugin_path, sha256));
    }
  }
  line(fmt::format("- wall time of the last invocation: {:.0f} s with {}", in.wall_seconds,
                   in.parallelism));
  line(
      "- machine-readable results: `results.sqlite` (one transaction per finished run); CSV "
      "exports in `csv/`");
  line();

  // figures
  line("## Figures");
  line();
  if (!in.figures_note.empty()) {
    line("Figures were not made: " + in.figures_note);
    line();
  }
  std::vector<std::pair<std::string, std::string>> figures = {
      {"fig1_filmstrip.png", "Fig. 1: a learned, successful insertion on each engine"},
      {"fig2_fd.png", "Fig. 2: value function and FD gradient steps"},
      {"fig3_reinforce.png", "Fig. 3: value function and REINFORCE gradient steps"},
      {"fig4_pi2.png", "Fig. 4: value function and PI² updates"}};
  for (const ReportGroup& g : in.groups) {  // one Fig. 5 per learning group
    const char* side = g.policy == "dmp" ? " left" : g.policy == "linear_gaussian" ? " right" : "";
    figures.emplace_back(
        "fig5_" + g.name + ".png",
        fmt::format("Fig. 5{}: learning curves of group {} ({} policy)", side, g.name, g.policy));
  }
  figures.emplace_back("transfer.png",
                       "transfer: success of a policy learned on one engine on another");
  // the seed's section 6, when the suite has those studies
  figures.emplace_back("robustness.png",
                       "section 6: success of the learned policies under the [robustness] "
                       "disturbances, against their magnitude");
  figures.emplace_back("stability.png",
                       "section 6: success of the learned policies under the [stability] "
                       "execution noise, against its σ");
  figures.emplace_back("sensitivity.png",
                       "section 6: runs that learned from each initial θ₀ ([sensitivity])");
  figures.emplace_back("dimensions.png",
                       "section 6: runs that learned against basis functions per learned DOF "
                       "([dimensions])");
  for (const auto& [file, caption] : figures) {
    if (fs::exists(fs::path(in.figures_dir) / file)) {
      line(fmt::format("![{}](figures/{})", caption, file));
      line();
      line("*" + caption + "*");
      line();
    }
  }

  if (!in.player.empty()) {
    line(
        fmt::format("Player: [{}]({}) plays the policy of Fig. 1 on each engine (its own "
                    "learned one, noise-free) side by side, with the contacts; open it in a "
                    "browser (one self-contained page, no network).",
                    in.player, in.player));
    line();
  }

  // learning tables
  for (const ReportGroup& g : in.groups) {
    line(fmt::format("## Learning: {} ({} policy, {} physics substeps per control step)", g.name,
                     g.policy, g.substeps));
    line();
    line(
        fmt::format("Success: seeds whose noise-free rollout passed the success test of task "
                    "`{}` within the budget. Rollouts: batch rollouts to success over the "
                    "learned seeds, median [quartiles]. Final cost: noise-free cost at the end "
                    "of each run, median over all seeds.",
                    g.task));
    line();
    line("| engine | learner | success | rollouts to success | final cost |");
    line("|---|---|---|---|---|");
    for (const std::string& b : in.backends) {
      const auto sums = summaries(store, g.name, b);
      for (const std::string& l : g.learners) {
        const auto it = sums.find(l);
        if (it == sums.end()) continue;
        const RunSummary& s = it->second;
        line(fmt::format("| {} | {} | {} | {} | {:.4g} |", b, l, rate_text(s),
                         median_iqr(s.rollouts), quantile(s.final_costs, 0.5)));
      }
    }
    line();

    // transfer
    line(
        fmt::format("### Transfer ({}): learned on the row's engine, run noise-free on the "
                    "column's",
                    g.name));
    line();
    line(
        "Only policies that learned the task on their own engine are transferred; each cell is "
        "successes / policies.");
    line();
    r += transfer_matrix(store, g.name, in.backends, "production");
    line();
  }

  // landscapes
  std::map<std::string, Grid> grids;
  if (in.landscape) {
    line("## Value function and update arrows (Figs. 2-4)");
    line();
    line(in.landscape_text + ".");
    line();
    line("| engine | grid points | success points | lowest cost | at (θ_y, θ_θ) |");
    line("|---|---|---|---|---|");
    for (const std::string& b : in.backends) {
      grids[b] = load_grid(store, b);
      const Grid& g = grids[b];
      int successes = 0;
      std::pair<double, double> best{kNaN, kNaN};
      double lowest = std::numeric_limits<double>::infinity();
      for (const auto& [at, cost] : g.cost) {
        successes += g.success.at(at);
        if (cost < lowest) {
          lowest = cost;
          best = at;
        }
      }
      // diverged points have no cost (NaN) and are never the lowest
      line(std::isnan(best.first)
               ? fmt::format("| {} | {} | {} | – | – |", b, g.cost.size(), successes)
               : fmt::format("| {} | {} | {} | {:.4g} | ({:.2f}, {:.2f}) |", b, g.cost.size(),
                             successes, lowest, best.first, best.second));
    }
    line();
    line("Overlap of the success regions (Jaccard index: points succeeding on both / on either):");
    line();
    if (in.backends.size() < 2) line("(one engine only: nothing to compare)");
    line("| engines | both | either | overlap |");
    line("|---|---|---|---|");
    for (std::size_t a = 0; a < in.backends.size(); ++a) {
      for (std::size_t c = a + 1; c < in.backends.size(); ++c) {
        const Overlap o = overlap(grids[in.backends[a]], grids[in.backends[c]]);
        line(fmt::format("| {} / {} | {} | {} | {} |", in.backends[a], in.backends[c], o.both,
                         o.either, o.either ? fmt::format("{:.2f}", o.value()) : std::string("–")));
      }
    }
    line();
    line(
        "Arrows that point downhill (positive dot product with −∇V, V from the value grid by "
        "central differences at the nearest grid node), in steep and flat parts (slope above "
        "or below the median slope at the arrow roots):");
    line();
    line("| engine | learner | downhill, steep | downhill, flat | zero or no estimate |");
    line("|---|---|---|---|---|");
    for (const std::string& b : in.backends) {
      for (const auto& [learner, s] : arrow_stats(store, grids[b], b)) {
        line(fmt::format("| {} | {} | {} | {} | {} |", b, learner, percent(s.steep_down, s.steep),
                         percent(s.flat_down, s.flat), s.zero));
      }
    }
    line();
  }

  if (in.refinement.enabled) r += discretisation_section(store, in);

  // seed section 6: robustness to pushes, DMP against the linear policy
  std::vector<std::string> robustness_claims;
  const auto half_text = [](double h) {
    return std::isnan(h) ? std::string("above the grid")
           : h == 0.0    ? std::string("below the grid")
                         : fmt::format("{:.3g}", h);
  };
  for (const ReportDisturbance& study : in.disturbances) {
    line(study.noise ? "## Stability under execution noise (the seed's section 6)"
                     : "## Robustness to pushes (the seed's section 6)");
    line();
    line(fmt::format(
        "Learned policies (every learned run of the groups in [{}]) rerun on their own "
        "engine, noise-free, under {}. Success per magnitude pooled over the distinct learned "
        "policies of one policy kind, with its Wilson 95% interval: runs of one group, engine "
        "and learner with a bit-identical learned θ count once (a noise-free learner, FD, "
        "learns one policy for every seed, and every episode's draws are common to all "
        "policies, so its repeats are not new trials; \"policies\" says how many distinct, of "
        "how many learned runs). The 50% magnitude is where the pooled rate falls to one half "
        "(linear between magnitudes). Data: `csv/{}.csv` (every run, `same_policy_as` the "
        "seed a repeat repeats); figure: `figures/{}.png`.",
        study.table, study.text, study.table, study.table));
    line();
    line(
        "| engine | policy | policies (learned runs) | magnitude: successes / episodes [Wilson "
        "95%] | 50% at |");
    line("|---|---|---|---|---|");
    for (const std::string& b : in.backends) {
      // m, k, n, distinct policies, learned runs
      std::map<std::string, std::vector<std::array<double, 5>>> curves;
      for (const auto& row : store.query(fmt::format(
               "SELECT policy, magnitude, sum(CASE WHEN seed = same_policy_as THEN successes "
               "ELSE 0 END), sum(CASE WHEN seed = same_policy_as THEN samples ELSE 0 END), "
               "sum(seed = same_policy_as), count(*) FROM ({}) WHERE backend = '{}' GROUP BY "
               "policy, magnitude ORDER BY policy, magnitude",
               disturbance_rows_query(study.table), b))) {
        curves[row[0]].push_back({std::stod(row[1]), std::stod(row[2]), std::stod(row[3]),
                                  std::stod(row[4]), std::stod(row[5])});
      }
      std::map<std::string, double> half;
      for (const auto& [policy, points] : curves) {
        std::string cells;
        std::vector<double> ms, rates;
        for (const auto& [m, k, n, policies, runs] : points) {
          const auto [lo, hi] = wilson_interval(static_cast<int>(k), static_cast<int>(n));
          cells += fmt::format("{}{:g}: {:.0f}/{:.0f} [{:.2f}, {:.2f}]", cells.empty() ? "" : "; ",
                               m, k, n, lo, hi);
          ms.push_back(m);
          rates.push_back(k / n);
        }
        half[policy] = half_success_magnitude(ms, rates);
        line(fmt::format("| {} | {} | {:.0f} ({:.0f}) | {} | {} |", b, policy, points.front()[3],
                         points.front()[4], cells, half_text(half[policy])));
        if (study.noise) {
          // "very unstable": already the grid's smallest noise above zero halves success
          const auto small =
              std::find_if(points.begin(), points.end(), [](const auto& p) { return p[0] > 0.0; });
          if (small != points.end()) {
            const auto [lo, hi] =
                wilson_interval(static_cast<int>((*small)[1]), static_cast<int>((*small)[2]));
            const std::string verdict = hi < 0.5   ? "agrees"
                                        : lo > 0.5 ? "does not agree"
                                                   : "inconclusive";
            robustness_claims.push_back(fmt::format(
                "- **{}, {} policy, section 6: \"the learned policies are very unstable\"** — "
                "{}. At the grid's smallest noise σ = {:g} N: {:.0f}/{:.0f} [{:.2f}, {:.2f}] "
                "succeed; 50% at σ = {} (agrees when the Wilson interval at that σ lies below "
                "one half, does not agree when above).",
                b, policy, verdict, (*small)[0], (*small)[1], (*small)[2], lo, hi,
                half_text(half[policy])));
          }
        }
      }
      if (curves.count("dmp") > 0 && curves.count("linear_gaussian") > 0) {
        // the claim: separated intervals at some magnitude, in one direction only
        bool linear_better = false, dmp_better = false;
        const auto& d = curves.at("dmp");
        const auto& l = curves.at("linear_gaussian");
        for (const auto& dp : d) {
          for (const auto& lp : l) {
            if (dp[0] != lp[0]) continue;
            const auto di = wilson_interval(static_cast<int>(dp[1]), static_cast<int>(dp[2]));
            const auto li = wilson_interval(static_cast<int>(lp[1]), static_cast<int>(lp[2]));
            if (li.first > di.second) linear_better = true;
            if (di.first > li.second) dmp_better = true;
          }
        }
        const std::string verdict = linear_better && !dmp_better   ? "agrees"
                                    : dmp_better && !linear_better ? "does not agree"
                                                                   : "inconclusive";
        robustness_claims.push_back(fmt::format(
            "- **{}, section 6: \"the linear stochastic policy is much better suited for the "
            "task … no matter what outside forces interact with the system\"** — {} under {}. "
            "50% success at: linear {}, DMP {} (a verdict needs the Wilson intervals apart at "
            "some magnitude, and never the other way).",
            b, verdict, study.noise ? "execution noise" : "pushes",
            half_text(half["linear_gaussian"]), half_text(half["dmp"])));
      }
    }
    line();
  }

  // seed section 6: "very sensitive to the initial parameters"
  if (in.sensitivity) {
    line("## Sensitivity to the initial parameters (the seed's section 6)");
    line();
    line(
        "The learning runs of the groups in [sensitivity] again from each initial θ₀, on every "
        "engine, learner and seed, with the learning run's own random streams (so the noise is "
        "paired across θ₀). Per θ₀: runs that learned the task within the budget, with the "
        "Wilson 95% interval, and the median rollouts to the first success among them. The "
        "claim **agrees** on an engine and learner when two θ₀ have disjoint intervals (where "
        "learning starts changes whether it succeeds, beyond chance), **does not agree** when "
        "every θ₀'s interval lies above one half (it learns from everywhere in the grid), and "
        "is inconclusive else. Data: `csv/sensitivity.csv`; figure: "
        "`figures/sensitivity.png`.");
    line();
    line(
        "| group | engine | learner | θ₀: learned / runs [Wilson 95%], median rollouts | verdict "
        "|");
    line("|---|---|---|---|---|");
    const auto rows = store.query(
        "SELECT grp, backend, learner, point, theta0, sum(learned), count(*) FROM sensitivity "
        "GROUP BY grp, backend, learner, point ORDER BY grp, backend, learner, point");
    std::map<std::tuple<std::string, std::string, std::string>, std::vector<std::size_t>> cases;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      cases[{rows[i][0], rows[i][1], rows[i][2]}].push_back(i);
    }
    for (const std::string& b : in.backends) {
      for (const auto& [what, indices] : cases) {
        const auto& [group, backend, learner] = what;
        if (backend != b) continue;
        std::string cells;
        std::vector<std::pair<double, double>> intervals;
        for (const std::size_t i : indices) {
          const int k = std::stoi(rows[i][5]), n = std::stoi(rows[i][6]);
          const auto interval = wilson_interval(k, n);
          intervals.push_back(interval);
          std::vector<double> to_success;
          for (const auto& r : store.query(fmt::format(
                   "SELECT rollouts_to_success FROM sensitivity WHERE grp = '{}' AND backend = "
                   "'{}' AND learner = '{}' AND point = {} AND learned = 1",
                   group, backend, learner, rows[i][3]))) {
            to_success.push_back(number(r[0]));
          }
          const std::string median =
              to_success.empty() ? "–" : fmt::format("{:.0f}", quantile(to_success, 0.5));
          std::string theta0 = rows[i][4];
          for (std::size_t at = theta0.find(';'); at != std::string::npos;
               at = theta0.find(';', at)) {
            theta0.replace(at, 1, ", ");
          }
          cells += fmt::format("{}({}): {}/{} [{:.2f}, {:.2f}], {}", cells.empty() ? "" : "; ",
                               theta0, k, n, interval.first, interval.second, median);
        }
        bool apart = false, everywhere = true;
        for (std::size_t a = 0; a < intervals.size(); ++a) {
          everywhere = everywhere && intervals[a].first > 0.5;
          for (std::size_t c = 0; c < a; ++c) {
            apart = apart || intervals[a].first > intervals[c].second ||
                    intervals[c].first > intervals[a].second;
          }
        }
        const std::string verdict = apart        ? "agrees"
                                    : everywhere ? "does not agree"
                                                 : "inconclusive";
        line(fmt::format("| {} | {} | {} | {} | {} |", group, backend, learner, cells, verdict));
        robustness_claims.push_back(fmt::format(
            "- **{}, {}, {}, section 6: \"the methods are very sensitive to the initial "
            "parameters\"** — {} ({} initial θ₀, \"Sensitivity to the initial parameters\").",
            backend, group, learner, verdict, indices.size()));
      }
    }
    line();
  }

  // seed section 6: "could not learn higher-dimensional parameters"
  if (in.dimensions) {
    line("## Higher-dimensional policies (the seed's section 6)");
    line();
    line(
        "The learning runs of the [dimensions] group again with p basis functions per learned "
        "DOF (spread evenly in time, every weight starting at the group's θ₀ value) and with "
        "each set of learned DOFs, on every engine with the section's learners and seeds "
        "(default: the group's learners, the suite's seeds), within its max_iterations (default: "
        "the group's budget). Per cell: runs that learned / runs, and the median rollouts to "
        "the first success among them. Runs of one cell with identical results (learned, "
        "iterations, final cost) count once: a learner whose rollouts are noise-free (FD) "
        "repeats one run for every seed, and repeats are not independent trials (\"×k\" "
        "says k seeds gave it). With x learned, the peg's x forcing is scaled by |x₀ − g_x|, "
        "0 on the seed task, so x's weights do not move the peg: they test how a learner "
        "copes with parameters that do nothing (REINFORCE's action noise on x still pushes "
        "it). The claim **does not agree** on an engine and learner when at the largest p "
        "the distinct runs of every DOF set pooled have a Wilson 95% interval above one half "
        "(it learns at the highest dimension), **agrees** when that interval lies below one "
        "half, and is inconclusive else. Data: `csv/dimensions.csv`; figure: "
        "`figures/dimensions.png`.");
    line();
    const auto bases_rows = store.query("SELECT DISTINCT bases FROM dimensions ORDER BY bases");
    std::string header = "| engine | learner | learned DOFs (parameters at the largest p) |";
    std::string rule = "|---|---|---|";
    for (const auto& b : bases_rows) {
      header += fmt::format(" p = {} |", b[0]);
      rule += "---|";
    }
    line(header);
    line(rule);
    const std::string largest = bases_rows.empty() ? "0" : bases_rows.back()[0];
    // (learned, distinct runs, seeds, rollouts to success of the distinct learned runs)
    struct Cell {
      int learned = 0, runs = 0, seeds = 0;
      std::vector<double> to_success;
    };
    const auto cell_of = [&](const std::string& where) {
      Cell c;
      for (const auto& r : store.query(
               "SELECT learned, rollouts_to_success, count(*) FROM dimensions WHERE " + where +
               " GROUP BY dofs, learned, rollouts_to_success, iterations, final_noise_free_cost")) {
        ++c.runs;
        c.seeds += std::stoi(r[2]);
        if (r[0] == "1") {
          ++c.learned;
          c.to_success.push_back(number(r[1]));
        }
      }
      return c;
    };
    std::vector<std::string> verdict_lines;
    for (const std::string& b : in.backends) {
      for (const auto& learner_row : store.query(fmt::format(
               "SELECT DISTINCT learner FROM dimensions WHERE backend = '{}' ORDER BY learner",
               b))) {
        const std::string& learner = learner_row[0];
        for (const auto& dofs_row : store.query(fmt::format(
                 "SELECT dofs, max(parameters) FROM dimensions WHERE backend = '{}' AND "
                 "learner = '{}' GROUP BY dofs ORDER BY length(dofs), dofs",
                 b, learner))) {
          std::string row =
              fmt::format("| {} | {} | {} ({}) |", b, learner, dofs_row[0], dofs_row[1]);
          for (const auto& base : bases_rows) {
            const Cell c = cell_of(
                fmt::format("backend = '{}' AND learner = '{}' AND dofs = '{}' AND bases = {}", b,
                            learner, dofs_row[0], base[0]));
            if (c.runs == 0) {
              row += " – |";
              continue;
            }
            row += fmt::format(
                " {}/{}{}, {} |", c.learned, c.runs,
                c.runs < c.seeds ? fmt::format(" (×{})", c.seeds / c.runs) : "",
                c.to_success.empty() ? "–" : fmt::format("{:.0f}", quantile(c.to_success, 0.5)));
          }
          line(row);
        }
        const Cell pooled = cell_of(
            fmt::format("backend = '{}' AND learner = '{}' AND bases = {}", b, learner, largest));
        const auto [lo, hi] = wilson_interval(pooled.learned, pooled.runs);
        const std::string verdict = lo > 0.5   ? "does not agree"
                                    : hi < 0.5 ? "agrees"
                                               : "inconclusive";
        verdict_lines.push_back(
            fmt::format("- {}, {}: at p = {}, {}/{} distinct runs learned "
                        "[{:.2f}, {:.2f}] — {}",
                        b, learner, largest, pooled.learned, pooled.runs, lo, hi, verdict));
        robustness_claims.push_back(fmt::format(
            "- **{}, {}, section 6: \"the methods could not learn higher-dimensional "
            "parameters\"** — {} (p = {}: {}/{} distinct runs learned, \"Higher-dimensional "
            "policies\").",
            b, learner, verdict, largest, pooled.learned, pooled.runs));
      }
    }
    line();
    for (const std::string& v : verdict_lines) line(v);
    line();
  }

  // the seed report's claims: about its task, so checked on the groups that run it
  line("## The seed report's claims, checked");
  line();
  std::vector<Claim> claims;
  std::string other_tasks;
  for (const ReportGroup& g : in.groups) {
    if (g.task != kSeedTask) {
      other_tasks +=
          fmt::format("{}`{}` (task `{}`)", other_tasks.empty() ? "" : ", ", g.name, g.task);
      continue;
    }
    for (const std::string& b : in.backends) {
      const auto sums = summaries(store, g.name, b);
      auto has = [&](const char* l) { return sums.count(l) > 0; };
      if (g.policy == "dmp" && has("fd") && has("reinforce") && has("pi2")) {
        const auto& fd = sums.at("fd");
        const auto& re = sums.at("reinforce");
        const auto& pi = sums.at("pi2");
        const bool agree = rank_key(re) < rank_key(pi) && rank_key(pi) < rank_key(fd);
        claims.push_back(
            {g.name, b, "DMP: \"REINFORCE outperformed PI² which outperformed Finite Differences\"",
             agree ? "agrees" : "does not agree",
             fmt::format("Seeds learned: REINFORCE {}, PI² {}, FD {}; rollouts to success (median "
                         "[quartiles]): REINFORCE {}, PI² {}, FD {}.",
                         rate_text(re), rate_text(pi), rate_text(fd), median_iqr(re.rollouts),
                         median_iqr(pi.rollouts), median_iqr(fd.rollouts))});
        const long budget = 50;
        const double c_re = median_cost_at(store, g.name, b, "reinforce", budget);
        const double c_pi = median_cost_at(store, g.name, b, "pi2", budget);
        const double c_fd = median_cost_at(store, g.name, b, "fd", budget);
        const bool estimated = !std::isnan(c_re) && !std::isnan(c_pi) && !std::isnan(c_fd);
        claims.push_back({g.name, b, "DMP: \"REINFORCE converges on a small cost quickly\"",
                          !estimated                   ? "no estimate"
                          : c_re < c_pi && c_re < c_fd ? "agrees"
                                                       : "does not agree",
                          fmt::format("Median noise-free cost after {} rollouts: REINFORCE "
                                      "{:.4g}, PI² {:.4g}, FD {:.4g}.",
                                      budget, c_re, c_pi, c_fd)});
      }
      if (g.policy == "linear_gaussian" && has("fd") && has("reinforce")) {
        const auto& fd = sums.at("fd");
        const auto& re = sums.at("reinforce");
        const long budget = 25;
        const double c_re = median_cost_at(store, g.name, b, "reinforce", budget);
        const double c_fd = median_cost_at(store, g.name, b, "fd", budget);
        claims.push_back(
            {g.name, b,
             "linear policy: \"REINFORCE is able to find a low cost region quicker\" than FD",
             std::isnan(c_re) || std::isnan(c_fd) ? "no estimate"
             : c_re < c_fd                        ? "agrees"
                                                  : "does not agree",
             fmt::format("Median noise-free cost after {} rollouts: REINFORCE {:.4g}, FD {:.4g}. "
                         "Seeds learned: REINFORCE {} (rollouts {}), FD {} (rollouts {}); the seed "
                         "saw FD learn first in its one run and called it not significant.",
                         budget, c_re, c_fd, rate_text(re), median_iqr(re.rollouts), rate_text(fd),
                         median_iqr(fd.rollouts))});
      }
    }
  }
  if (!other_tasks.empty()) {
    line(fmt::format("Not checked for groups {}: the seed's claims are about its task, `{}`.",
                     other_tasks, kSeedTask));
    line();
  }
  for (const Claim& c : claims) {
    line(fmt::format("- **{}, group {} ({} substeps), {}** — {}. {}", c.engine, c.group,
                     substeps_of(in, c.group), c.claim, c.verdict, c.numbers));
  }
  if (in.landscape) {
    for (const std::string& b : in.backends) {
      const auto stats = arrow_stats(store, grids[b], b);
      if (stats.empty()) continue;
      bool never_worse_steep = true;
      bool some_better_steep = false;
      bool estimated = true;
      std::string numbers;
      std::string noisiest;
      double worst = 2.0;
      for (const auto& [learner, s] : stats) {
        if (s.steep == 0 || s.flat == 0) {  // no arrow in one part: nothing to compare
          estimated = false;
          numbers += fmt::format("{}{} no estimate ({} steep, {} flat arrows)",
                                 numbers.empty() ? "" : "; ", learner, s.steep, s.flat);
          continue;
        }
        const double steep = static_cast<double>(s.steep_down) / s.steep;
        const double flat = static_cast<double>(s.flat_down) / s.flat;
        if (!(steep >= flat)) never_worse_steep = false;
        if (steep > flat) some_better_steep = true;
        numbers += fmt::format("{}{} {:.0f}% steep / {:.0f}% flat", numbers.empty() ? "" : "; ",
                               learner, 100 * steep, 100 * flat);
        if (s.down_fraction() < worst) {
          worst = s.down_fraction();
          noisiest = learner;
        }
      }
      line(fmt::format(
          "- **{}, Figs. 2-4: \"in the steeper areas all methods give updates in the correct "
          "direction; they have trouble where the cost flattens\"** — {}. Downhill arrows: {}.",
          b,
          !estimated           ? "no estimate"
          : !never_worse_steep ? "does not agree"
          : some_better_steep  ? "agrees"
                               : "no difference between steep and flat parts was measured",
          numbers));
      line(fmt::format(
          "- **{}, Fig. 4: \"PI² has the noisiest updates\"** — {}: the learner with the fewest "
          "downhill arrows is {}.",
          b,
          noisiest.empty()    ? "no estimate"
          : noisiest == "pi2" ? "agrees"
                              : "does not agree",
          noisiest.empty() ? "–" : noisiest));
    }
  }
  for (const std::string& c : robustness_claims) line(c);
  if (claims.empty() && robustness_claims.empty() && !in.landscape) {
    // e.g. only learners beyond the seed: its claims compare FD, REINFORCE and PI²
    line(
        "No claim of the seed's applies: they compare FD, REINFORCE and PI² on its task, over "
        "its value landscape, and under its section-6 studies, and this suite has none of "
        "these.");
  }
  line();
  r += claims_across_steps(in, claims);

  line("## Parameters used");
  line();
  line(fmt::format("The suite file `{}`:", in.suite_path));
  line();
  line("```toml");
  r += in.suite_text;
  if (!in.suite_text.empty() && in.suite_text.back() != '\n') line();
  line("```");
  std::vector<std::string> shown;  // each experiment file once, however many groups use it
  for (const ReportGroup& g : in.groups) {
    if (std::find(shown.begin(), shown.end(), g.experiment_path) != shown.end()) continue;
    shown.push_back(g.experiment_path);
    std::string users;
    for (const ReportGroup& o : in.groups) {
      if (o.experiment_path != g.experiment_path) continue;
      users += (users.empty() ? "`" : ", `") + o.name + "`";
      if (!o.sets.empty()) {
        std::string sets;
        for (const std::string& s : o.sets) sets += (sets.empty() ? "`" : "`, `") + s;
        users += " (with " + sets + "`)";
      }
    }
    line();
    line(fmt::format("The experiment file of {}, `{}`:", users, g.experiment_path));
    line();
    line("```toml");
    const std::string text = read_file(g.experiment_path);
    r += text;
    if (!text.empty() && text.back() != '\n') line();
    line("```");
  }

  std::ofstream out(path);
  if (!out) throw RunError("cannot write '" + path + "'");
  out << r;
  if (!out) throw RunError("cannot write '" + path + "'");
}

}  // namespace peglab
