// The refinement study's tables, probes, exports and report part ("Discretisation").

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "peglab/studies/landscape.hpp"
#include "peglab/studies/refinement.hpp"

namespace peglab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double number(const std::string& text) { return text.empty() ? kNaN : std::stod(text); }

std::string theta_text(std::string theta) {
  std::replace(theta.begin(), theta.end(), ';', ',');
  return "(" + theta + ")";
}

using Point = std::pair<double, double>;

// A grid point is suspect at the reference step when its outcome there differs from a grid
// neighbour's, another engine's or its own at the experiment's step
bool suspect(const std::map<Point, bool>& mine,
             const std::map<std::string, std::map<Point, bool>>& reference,
             const std::map<Point, bool>& production, const std::vector<double>& ys,
             const std::vector<double>& ts, std::size_t i, std::size_t j, bool ok) {
  const Point at{ys[i], ts[j]};
  bool odd = production.count(at) && production.at(at) != ok;
  for (const auto& [other, points] : reference) {
    const auto o = points.find(at);
    odd = odd || (o != points.end() && o->second != ok);
  }
  const std::pair<long, long> steps[] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  for (const auto& [di, dj] : steps) {
    const long ni = static_cast<long>(i) + di, nj = static_cast<long>(j) + dj;
    if (ni < 0 || nj < 0 || ni >= static_cast<long>(ys.size()) ||
        nj >= static_cast<long>(ts.size())) {
      continue;
    }
    const auto n = mine.find({ys[static_cast<std::size_t>(ni)], ts[static_cast<std::size_t>(nj)]});
    odd = odd || (n != mine.end() && n->second != ok);
  }
  return odd;
}

}  // namespace

std::vector<TableSpec> StepRefinementStudy::tables() const {
  return {{"refinement",
           {{"point", ColumnType::integer},
            {"theta", ColumnType::text},
            {"backend", ColumnType::text},
            {"substeps", ColumnType::integer},
            {"dt", ColumnType::real},
            {"outcome", ColumnType::text},
            {"x", ColumnType::real},
            {"y", ColumnType::real},
            {"theta_final", ColumnType::real},
            {"deviation", ColumnType::real},
            {"step_difference", ColumnType::real},
            {"observed_order", ColumnType::real},
            {"impact_speed", ColumnType::real},
            {"max_penetration", ColumnType::real},
            {"perturbed", ColumnType::integer},
            {"perturbed_successes", ColumnType::integer},
            {"perturbed_outcome_changes", ColumnType::integer},
            {"perturbed_spread", ColumnType::real},
            {"converged_substeps", ColumnType::integer},
            {"verdict", ColumnType::text},
            {"reason", ColumnType::text},
            {"engine_order", ColumnType::real}},
           {"point", "backend", "substeps"}},
          {"refinement_pairs",
           {{"point", ColumnType::integer},
            {"substeps", ColumnType::integer},
            {"backend_a", ColumnType::text},
            {"backend_b", ColumnType::text},
            {"distance", ColumnType::real},
            {"same_outcome", ColumnType::integer}},
           {"point", "substeps", "backend_a", "backend_b"}},
          {"probes",
           {{"backend", ColumnType::text},
            {"theta_y", ColumnType::real},
            {"theta_theta", ColumnType::real},
            {"substeps", ColumnType::integer},
            {"samples", ColumnType::integer},
            {"successes", ColumnType::integer},
            {"success", ColumnType::integer},
            {"indeterminate", ColumnType::integer}},
           {"backend", "theta_y", "theta_theta"}}};
}

// Landscape points whose outcome at the reference step may be indeterminate (suspect()),
// each rerun probe_samples times at the reference step from starts perturbed by [refinement]
// perturb; a point whose reruns do not all end as it did is indeterminate.
Unit StepRefinementStudy::probe_unit(const std::string& backend, const ResultStore& store) const {
  Unit u;
  u.key = "probe/" + backend;
  u.kind = "probe";
  const LandscapeStudy& l = *landscape();
  u.expected_cost = episode_cost(*l.base().task, reference_substeps_) * probe_samples_ * 10.0;
  std::map<std::string, std::map<Point, bool>> reference;
  std::map<Point, bool> production;
  for (const auto& row :
       store.query("SELECT backend, role, theta_y, theta_theta, success FROM landscape")) {
    const Point at{std::stod(row[2]), std::stod(row[3])};
    if (row[1] == "reference") reference[row[0]][at] = row[4] == "1";
    if (row[1] == "production" && row[0] == backend) production[at] = row[4] == "1";
  }
  const std::vector<double> ys = l.ys(), ts = l.thetas();
  struct Suspect {
    std::size_t i, j;
    bool success;
  };
  std::vector<Suspect> suspects;
  const std::map<Point, bool>& mine = reference[backend];
  for (std::size_t i = 0; i < ys.size(); ++i) {
    for (std::size_t j = 0; j < ts.size(); ++j) {
      const auto it = mine.find({ys[i], ts[j]});
      if (it == mine.end()) continue;
      if (suspect(mine, reference, production, ys, ts, i, j, it->second)) {
        suspects.push_back({i, j, it->second});
      }
    }
  }
  u.run = [this, &l, backend, ys, ts, suspects]() -> std::vector<StoreRows> {
    StoreRows rows("probes");
    for (const Suspect& p : suspects) {
      if (stop_requested()) return {};
      int successes = 0;
      for (int k = 0; k < probe_samples_; ++k) {
        std::unique_ptr<World> world = perturbed_world(
            context_.catalog().backends.at(backend).create(l.base().settings_for(backend)),
            settings_.perturbation, StreamKey{p.i, p.j, 2, static_cast<std::uint64_t>(k)});
        ProblemRollouts rollouts(l.base(), std::move(world), reference_substeps_);
        rollouts.run(Eigen::Vector2d(ys[p.i], ts[p.j]), StreamKey{0}, true);
        successes += rollouts.succeeded();
      }
      const int expected = p.success ? probe_samples_ : 0;
      rows.add({{"backend", backend},
                {"theta_y", ys[p.i]},
                {"theta_theta", ts[p.j]},
                {"substeps", static_cast<long long>(reference_substeps_)},
                {"samples", static_cast<long long>(probe_samples_)},
                {"successes", static_cast<long long>(successes)},
                {"success", static_cast<long long>(p.success)},
                {"indeterminate", static_cast<long long>(successes != expected)}});
    }
    return {rows};
  };
  return u;
}

void StepRefinementStudy::export_csv(const ResultStore& store,
                                     const std::filesystem::path& csv) const {
  store.export_csv(
      "SELECT point, theta, backend, substeps, dt, outcome, x, y, theta_final, deviation, "
      "step_difference, observed_order, impact_speed, max_penetration, perturbed, "
      "perturbed_successes, perturbed_outcome_changes, perturbed_spread, converged_substeps, "
      "verdict, engine_order FROM refinement ORDER BY point, backend, substeps",
      (csv / "refinement.csv").string());
  store.export_csv(
      "SELECT point, substeps, backend_a, backend_b, distance, same_outcome FROM "
      "refinement_pairs ORDER BY point, substeps, backend_a, backend_b",
      (csv / "refinement_pairs.csv").string());
  store.export_csv(
      "SELECT backend, theta_y, theta_theta, substeps, samples, successes, success, "
      "indeterminate FROM probes ORDER BY backend, theta_y, theta_theta",
      (csv / "probes.csv").string());
}

std::vector<FigureSpec> StepRefinementStudy::figures(const ResultStore&) const {
  if (points_.empty()) return {};
  return {{"refinement.png",
           "deviation_against_step",
           {},
           "each engine's deviation from its own finest physics step, against the step"}};
}

void StepRefinementStudy::report(const ResultStore& store, ReportWriter& out) const {
  const int production = production_substeps();
  const double period = base_.task->episode().control_period;
  std::string ladder;
  for (int n : settings_.substeps) ladder += (ladder.empty() ? "" : ", ") + std::to_string(n);
  out.line("## Discretisation: what changes with the physics step");
  out.line();
  out.line(fmt::format(
      "Each engine integrates the same control inputs with its own physics step dt = control "
      "period / substeps; a result that changes when dt is refined is a property of the "
      "discretisation, not of the engine. Experiment step: {} substeps (dt {:.4g} s); "
      "reference step: {} substeps (dt {:.4g} s); refinement ladder {}; tolerance {:g} "
      "(largest pose distance over the episode from the engine's finest run); start "
      "perturbations {:g} with {} reruns per step. Data: `csv/refinement.csv`, "
      "`csv/refinement_pairs.csv`, `csv/probes.csv`; `peglab refine` reruns any point.",
      production, period / production, reference_substeps_, period / reference_substeps_, ladder,
      settings_.tolerance, settings_.perturbation, settings_.samples));
  out.line();
  headline(store, out);
  if (!points_.empty()) {
    report_points(store, out);
    report_pairs(store, out);
    report_converged(store, out);
    for (const FigureSpec& f : figures(store)) out.figure(f.file, f.caption);
  }
  if (landscape() != nullptr &&
      !load_value_grid(store, context_.backends().front(), "reference").success.empty()) {
    report_grids(store, out);
    if (landscape_substeps_.size() > 1) report_grid_ladder(store, out);
    report_grid_pairs(store, out);
    report_warnings(store, out);
    report_probes(store, out);
  }
}

// The discretisation verdict in two lines, right after the findings: whether the
// experiment's step is converged on each engine's refined points and how much of each
// engine's value grid changes at the reference step
void StepRefinementStudy::headline(const ResultStore& store, ReportWriter& out) const {
  const int production = production_substeps();
  std::map<std::string, int> slower, settled, unsettled;  // engine -> points
  for (const auto& row : store.query(
           "SELECT backend, verdict, converged_substeps FROM refinement WHERE substeps = (SELECT "
           "MAX(substeps) FROM refinement)")) {
    if (row[1] == "converged") ++(std::stoi(row[2]) <= production ? settled : slower)[row[0]];
    if (row[1] == "not converged") ++unsettled[row[0]];
  }
  std::string engines;
  for (const std::string& b : context_.backends()) {
    std::string text = fmt::format("{}: {} point(s) converged at or before {} substeps", b,
                                   settled[b], production);
    if (slower[b] > 0) text += fmt::format(", {} only at a finer step", slower[b]);
    if (unsettled[b] > 0) text += fmt::format(", {} not within the ladder", unsettled[b]);
    if (landscape() != nullptr && !load_value_grid(store, b, "reference").success.empty()) {
      text += "; value grid's own overlap with the reference step " +
              overlap_text(overlap(load_value_grid(store, b, "production"),
                                   load_value_grid(store, b, "reference")));
    }
    engines += (engines.empty() ? "" : "; ") + text;
  }
  if (points_.empty() && landscape() == nullptr) return;
  out.headline(fmt::format(
      "**Discretisation** (the experiment's step, {} substeps, against the refinement "
      "ladder and the reference step of {} substeps; \"Discretisation\" below): {}.\n\n",
      production, reference_substeps_, engines));
}

void StepRefinementStudy::report_points(const ResultStore& store, ReportWriter& out) const {
  const int production = production_substeps();
  out.line("### Refined episodes");
  out.line();
  out.line(
      "Per point θ and engine: the verdict, the converged step (the coarsest from which every "
      "finer step ends the same way within the tolerance), the observed order of convergence, "
      "the outcome at the experiment's step and at the finest, and the deviation from the "
      "finest at the experiment's step.");
  out.line();
  out.line(
      "| θ | engine | verdict | converged at | order | outcome at experiment step | outcome "
      "at finest | deviation at experiment step |");
  out.line("|---|---|---|---|---|---|---|---|");
  for (const auto& row : store.query(fmt::format(
           "SELECT f.theta, f.backend, f.verdict, f.converged_substeps, f.engine_order, "
           "(SELECT outcome FROM refinement p WHERE p.point = f.point AND p.backend = f.backend "
           "AND p.substeps = {}), f.outcome, (SELECT deviation FROM refinement p WHERE p.point "
           "= f.point AND p.backend = f.backend AND p.substeps = {}), f.reason, f.point FROM "
           "refinement f WHERE f.substeps = (SELECT MAX(substeps) FROM refinement) ORDER BY "
           "f.point, f.backend",
           production, production))) {
    const double order = number(row[4]);
    out.line(fmt::format(
        "| {} | {} | {}{} | {} | {} | {} | {} | {} |", theta_text(row[0]), row[1], row[2],
        row[2] == "converged" ? "" : " (" + row[8] + ")", row[3] == "0" ? "–" : row[3],
        std::isnan(order) ? "–" : fmt::format("{:.2f}", order), row[5].empty() ? "–" : row[5],
        row[6], row[7].empty() ? "–" : fmt::format("{:.3g}", number(row[7]))));
  }
  out.line();
}

void StepRefinementStudy::report_pairs(const ResultStore& store, ReportWriter& out) const {
  out.line(
      "Largest difference between engines over the episode [m, rad] and whether their outcomes "
      "agree, at the experiment's step and at the finest:");
  out.line();
  out.line("| θ | engines | at experiment step | at finest |");
  out.line("|---|---|---|---|");
  for (const auto& row : store.query(fmt::format(
           "SELECT (SELECT theta FROM refinement WHERE point = a.point LIMIT 1), a.backend_a, "
           "a.backend_b, a.distance, a.same_outcome, b.distance, b.same_outcome FROM "
           "refinement_pairs a JOIN refinement_pairs b ON a.point = b.point AND a.backend_a = "
           "b.backend_a AND a.backend_b = b.backend_b AND b.substeps = (SELECT MAX(substeps) "
           "FROM refinement_pairs) WHERE a.substeps = {} ORDER BY a.point, a.backend_a, "
           "a.backend_b",
           production_substeps()))) {
    auto cell = [](const std::string& d, const std::string& same) {
      return fmt::format("{:.3g} ({})", number(d), same == "1" ? "same outcome" : "differ");
    };
    out.line(fmt::format("| {} | {} / {} | {} | {} |", theta_text(row[0]), row[1], row[2],
                         cell(row[3], row[4]), cell(row[5], row[6])));
  }
  out.line();
}

void StepRefinementStudy::report_converged(const ResultStore& store, ReportWriter& out) const {
  std::map<std::string, std::vector<int>> converged_at;       // engine -> converged substeps
  std::map<std::string, std::vector<std::string>> unsettled;  // engine -> points
  for (const auto& row : store.query(
           "SELECT theta, backend, verdict, converged_substeps FROM refinement WHERE substeps = "
           "(SELECT MAX(substeps) FROM refinement) ORDER BY point, backend")) {
    if (row[2] == "converged") converged_at[row[1]].push_back(std::stoi(row[3]));
    if (row[2] == "not converged") unsettled[row[1]].push_back(theta_text(row[0]));
  }
  const double period = base_.task->episode().control_period;
  out.line("Each engine's converged step, over the points whose outcome is determinate:");
  out.line();
  for (const std::string& b : context_.backends()) {
    const auto& c = converged_at[b];
    const int worst = c.empty() ? 0 : *std::max_element(c.begin(), c.end());
    std::string text = c.empty() ? "no point converged within the ladder"
                                 : fmt::format(
                                       "{} substeps (dt {:.4g} s) serve all {} converged "
                                       "point(s)",
                                       worst, period / worst, c.size());
    if (!unsettled[b].empty()) {
      std::string list;
      for (const std::string& p : unsettled[b]) list += (list.empty() ? "" : ", ") + p;
      text += "; not converged within the ladder at " + list;
    }
    if (!c.empty()) {
      text += worst <= production_substeps() ? "; the experiment's step is converged on them"
                                             : "; the experiment's step is coarser than that";
    }
    out.line(fmt::format("- {}: {}.", b, text));
  }
  out.line();
}

}  // namespace peglab
