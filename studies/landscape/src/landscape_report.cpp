// The landscape study's tables, grids as read back, exports, figures and report part.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "peglab/stats/compare.hpp"
#include "peglab/stats/stats.hpp"
#include "peglab/studies/landscape.hpp"

namespace peglab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double number(const std::string& text) { return text.empty() ? kNaN : std::stod(text); }

std::size_t nearest(const std::vector<double>& axis, double v) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < axis.size(); ++i) {
    if (std::abs(axis[i] - v) < std::abs(axis[best] - v)) best = i;
  }
  return best;
}

// -grad V at the grid node nearest (y, t), by central differences (one-sided at edges)
std::optional<std::pair<double, double>> downhill(const ValueGrid& g, double y, double t) {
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

std::string percent(int part, int whole) {
  return whole ? fmt::format("{:.0f}% ({}/{})", 100.0 * part / whole, part, whole) : "–";
}

}  // namespace

ValueGrid load_value_grid(const ResultStore& store, const std::string& backend,
                          const std::string& role, int substeps) {
  ValueGrid g;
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

double Overlap::value() const { return either ? static_cast<double>(both) / either : kNaN; }

Overlap overlap(const ValueGrid& a, const ValueGrid& b) {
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

double ArrowStats::down_fraction() const {
  const int n = steep + flat;
  return n ? static_cast<double>(steep_down + flat_down) / n : kNaN;
}

std::map<std::string, ArrowStats> arrow_stats(const ResultStore& store, const ValueGrid& grid,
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

std::vector<TableSpec> LandscapeStudy::tables() const {
  return {{"landscape",
           {{"backend", ColumnType::text},
            {"substeps", ColumnType::integer},
            {"role", ColumnType::text},
            {"theta_y", ColumnType::real},
            {"theta_theta", ColumnType::real},
            {"cost", ColumnType::real},
            {"success", ColumnType::integer},
            {"diverged", ColumnType::integer},
            {"impact_speed", ColumnType::real},
            {"max_penetration", ColumnType::real}},
           {"backend", "substeps", "theta_y", "theta_theta"}},
          {"arrows",
           {{"backend", ColumnType::text},
            {"learner", ColumnType::text},
            {"theta_y", ColumnType::real},
            {"theta_theta", ColumnType::real},
            {"step_y", ColumnType::real},
            {"step_theta", ColumnType::real},
            {"used", ColumnType::integer},
            {"excluded", ColumnType::integer}},
           {"backend", "learner", "theta_y", "theta_theta"}}};
}

void LandscapeStudy::export_csv(const ResultStore& store, const std::filesystem::path& csv) const {
  store.export_csv(
      "SELECT backend, substeps, role, theta_y, theta_theta, cost, success, diverged, "
      "impact_speed, max_penetration FROM landscape ORDER BY backend, substeps, theta_y, "
      "theta_theta",
      (csv / "landscape.csv").string());
  store.export_csv(fmt::format("SELECT backend, learner, theta_y, theta_theta, step_y, step_theta, "
                               "used, excluded, {} AS rollouts, {} AS exploration_variance FROM "
                               "arrows ORDER BY backend, learner, theta_y, theta_theta",
                               arrow_rollouts_, arrow_variance_),
                   (csv / "arrows.csv").string());
}

std::vector<FigureSpec> LandscapeStudy::figures(const ResultStore&) const {
  std::vector<FigureSpec> out;
  if (arrow_learners_.empty()) {
    out.push_back({"landscape.png",
                   "value_and_arrows",
                   {""},
                   "the noise-free value function over the two learned parameters"});
  }
  for (const std::string& l : arrow_learners_) {
    out.push_back({"arrows_" + l + ".png",
                   "value_and_arrows",
                   {l},
                   fmt::format("value function and the {} update at each arrow root", l)});
  }
  return out;
}

void LandscapeStudy::report(const ResultStore& store, ReportWriter& out) const {
  out.line("## Value function and update arrows (Figs. 2-4)");
  out.line();
  out.line(fmt::format(
      "θ_y ∈ [{}, {}], θ_θ ∈ [{}, {}] (the policy's two learned parameters), value grid {}, "
      "arrows every {} from {} rollouts each with exploration variance {}, experiment {}. Data: "
      "`csv/landscape.csv`, `csv/arrows.csv`.",
      y_min_, y_max_, theta_min_, theta_max_, granularity_, arrow_granularity_, arrow_rollouts_,
      arrow_variance_, experiment_path_));
  out.line();
  out.line("| engine | grid points | success points | lowest cost | at (θ_y, θ_θ) |");
  out.line("|---|---|---|---|---|");
  for (const std::string& b : context_.backends()) {
    const ValueGrid g = load_value_grid(store, b);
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
    out.line(std::isnan(best.first)
                 ? fmt::format("| {} | {} | {} | – | – |", b, g.cost.size(), successes)
                 : fmt::format("| {} | {} | {} | {:.4g} | ({:.2f}, {:.2f}) |", b, g.cost.size(),
                               successes, lowest, best.first, best.second));
  }
  out.line();
  report_overlap(store, out);
  report_arrows(store, out);
}

void LandscapeStudy::report_overlap(const ResultStore& store, ReportWriter& out) const {
  const std::vector<std::string>& backends = context_.backends();
  out.line(
      "Overlap of the success regions (Jaccard index: points succeeding on both / on either):");
  out.line();
  if (backends.size() < 2) {
    out.line("(one engine only: nothing to compare)");
    out.line();
    return;
  }
  out.line("| engines | both | either | overlap |");
  out.line("|---|---|---|---|");
  for (std::size_t a = 0; a < backends.size(); ++a) {
    for (std::size_t c = a + 1; c < backends.size(); ++c) {
      const Overlap o =
          overlap(load_value_grid(store, backends[a]), load_value_grid(store, backends[c]));
      out.line(fmt::format("| {} / {} | {} | {} | {} |", backends[a], backends[c], o.both, o.either,
                           o.either ? fmt::format("{:.2f}", o.value()) : "–"));
    }
  }
  out.line();
}

// The arrows' directions against the value grid, their figures, and the claim about steep
// and flat parts (the seed's Figs. 2-4: "in the steeper areas all methods give updates in
// the correct direction; they have trouble where the cost flattens")
void LandscapeStudy::report_arrows(const ResultStore& store, ReportWriter& out) const {
  out.line(
      "Arrows that point downhill (positive dot product with −∇V, V from the value grid by "
      "central differences at the nearest grid node), in steep and flat parts (slope above "
      "or below the median slope at the arrow roots):");
  out.line();
  out.line("| engine | learner | downhill, steep | downhill, flat | zero or no estimate |");
  out.line("|---|---|---|---|---|");
  for (const std::string& b : context_.backends()) {
    for (const auto& [learner, s] : arrow_stats(store, load_value_grid(store, b), b)) {
      out.line(fmt::format("| {} | {} | {} | {} | {} |", b, learner, percent(s.steep_down, s.steep),
                           percent(s.flat_down, s.flat), s.zero));
    }
  }
  out.line();
  for (const FigureSpec& f : figures(store)) out.figure(f.file, f.caption);
  std::vector<Finding> family;
  for (const std::string& b : context_.backends()) {
    const auto stats = arrow_stats(store, load_value_grid(store, b), b);
    if (stats.empty()) continue;
    std::vector<Comparison> parts;
    std::string effect;
    int arrows = 0;
    bool estimated = true;
    for (const auto& [learner, s] : stats) {
      // no arrow in one part: nothing to compare
      estimated = estimated && s.steep > 0 && s.flat > 0;
      // the level each test gets for the sample count: Bonferroni over learners and engines
      const double alpha =
          kClaimAlpha / static_cast<double>(stats.size() * context_.backends().size());
      parts.push_back(compare_rates(s.steep_down, s.steep, s.flat_down, s.flat, alpha));
      effect += fmt::format("{}{} {}/{} steep, {}/{} flat", effect.empty() ? "" : "; ", learner,
                            s.steep_down, s.steep, s.flat_down, s.flat);
      arrows = std::max(arrows, s.steep + s.flat);
    }
    const Comparison c =
        all_of(parts,
               "every learner's arrows downhill more often in the steep part than in the flat part "
               "(one-sided Fisher exact test per learner; intersection-union over the learners)");
    Finding f;
    f.claim =
        "Figs. 2-4: \"in the steeper areas all methods give updates in the correct direction; "
        "they have trouble where the cost flattens\"";
    f.engine = b;
    f.test = c.test;
    f.p_for = estimated ? c.p_for : std::numeric_limits<double>::quiet_NaN();
    f.p_against = estimated ? c.p_against : std::numeric_limits<double>::quiet_NaN();
    f.effect = "downhill arrows: " + effect;
    f.sample = fmt::format("{} arrows per learner", arrows);
    f.to_decide = sample_to_decide(c.needed, "arrows per part and learner",
                                   "each test at level 0.05 divided by the learners and "
                                   "engines: a conservative count");
    family.push_back(std::move(f));
  }
  out.claims(std::move(family));
}

}  // namespace peglab
