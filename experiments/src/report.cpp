#include "peglab/experiments/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "peglab/core/errors.hpp"

namespace peglab {
namespace {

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

Grid load_grid(const ResultStore& store, const std::string& backend) {
  Grid g;
  for (const auto& row : store.query(fmt::format(
           "SELECT theta_y, theta_theta, cost, success FROM landscape WHERE backend = '{}'",
           backend))) {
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

}  // namespace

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
  line(fmt::format("- wall time of the last invocation: {:.0f} s with {} thread(s)",
                   in.wall_seconds, in.jobs));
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
  for (const auto& [file, caption] : figures) {
    if (fs::exists(fs::path(in.figures_dir) / file)) {
      line(fmt::format("![{}](figures/{})", caption, file));
      line();
      line("*" + caption + "*");
      line();
    }
  }

  // learning tables
  for (const ReportGroup& g : in.groups) {
    line(fmt::format("## Learning: {} ({} policy)", g.name, g.policy));
    line();
    line(
        "Success: seeds whose noise-free rollout inserted the peg within the budget. Rollouts: "
        "batch rollouts to success over the learned seeds, median [quartiles]. Final cost: "
        "noise-free cost at the end of each run, median over all seeds.");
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
    std::string header = "| learned on \\ run on |";
    std::string rule = "|---|";
    for (const std::string& b : in.backends) {
      header += " " + b + " |";
      rule += "---|";
    }
    line(header);
    line(rule);
    for (const std::string& source : in.backends) {
      std::string row = "| " + source + " |";
      for (const std::string& target : in.backends) {
        const auto q = store.query(fmt::format(
            "SELECT COUNT(*), COALESCE(SUM(success), 0) FROM transfer WHERE grp = '{}' AND "
            "source_backend = '{}' AND target_backend = '{}'",
            g.name, source, target));
        const int n = std::stoi(q[0][0]), ok = std::stoi(q[0][1]);
        row += n ? fmt::format(" {}/{} |", ok, n) : " – |";
      }
      line(row);
    }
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
      line(fmt::format("| {} | {} | {} | {:.4g} | ({:.2f}, {:.2f}) |", b, g.cost.size(), successes,
                       lowest, best.first, best.second));
    }
    line();
    line("Overlap of the success regions (Jaccard index: points succeeding on both / on either):");
    line();
    if (in.backends.size() < 2) line("(one engine only: nothing to compare)");
    line("| engines | both | either | overlap |");
    line("|---|---|---|---|");
    for (std::size_t a = 0; a < in.backends.size(); ++a) {
      for (std::size_t c = a + 1; c < in.backends.size(); ++c) {
        const Grid& ga = grids[in.backends[a]];
        const Grid& gc = grids[in.backends[c]];
        int both = 0, either = 0;
        for (const auto& [at, ok] : ga.success) {
          const auto it = gc.success.find(at);
          const bool other = it != gc.success.end() && it->second;
          both += ok && other;
          either += ok || other;
        }
        line(fmt::format(
            "| {} / {} | {} | {} | {} |", in.backends[a], in.backends[c], both, either,
            either ? fmt::format("{:.2f}", static_cast<double>(both) / either) : std::string("–")));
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

  // the seed report's claims
  line("## The seed report's claims, checked");
  line();
  for (const ReportGroup& g : in.groups) {
    for (const std::string& b : in.backends) {
      const auto sums = summaries(store, g.name, b);
      auto has = [&](const char* l) { return sums.count(l) > 0; };
      if (g.policy == "dmp" && has("fd") && has("reinforce") && has("pi2")) {
        const auto& fd = sums.at("fd");
        const auto& re = sums.at("reinforce");
        const auto& pi = sums.at("pi2");
        const bool agree = rank_key(re) < rank_key(pi) && rank_key(pi) < rank_key(fd);
        line(fmt::format(
            "- **{}, DMP: \"REINFORCE outperformed PI² which outperformed Finite Differences\"** "
            "— {}. Seeds learned: REINFORCE {}, PI² {}, FD {}; rollouts to success (median "
            "[quartiles]): REINFORCE {}, PI² {}, FD {}.",
            b, agree ? "agrees" : "does not agree", rate_text(re), rate_text(pi), rate_text(fd),
            median_iqr(re.rollouts), median_iqr(pi.rollouts), median_iqr(fd.rollouts)));
        const long budget = 50;
        const double c_re = median_cost_at(store, g.name, b, "reinforce", budget);
        const double c_pi = median_cost_at(store, g.name, b, "pi2", budget);
        const double c_fd = median_cost_at(store, g.name, b, "fd", budget);
        const bool quick = c_re < c_pi && c_re < c_fd;
        line(fmt::format(
            "- **{}, DMP: \"REINFORCE converges on a small cost quickly\"** — {}. Median "
            "noise-free cost after {} rollouts: REINFORCE {:.4g}, PI² {:.4g}, FD {:.4g}.",
            b, quick ? "agrees" : "does not agree", budget, c_re, c_pi, c_fd));
      }
      if (g.policy == "linear_gaussian" && has("fd") && has("reinforce")) {
        const auto& fd = sums.at("fd");
        const auto& re = sums.at("reinforce");
        const long budget = 25;
        const double c_re = median_cost_at(store, g.name, b, "reinforce", budget);
        const double c_fd = median_cost_at(store, g.name, b, "fd", budget);
        line(fmt::format(
            "- **{}, linear policy: \"REINFORCE is able to find a low cost region quicker\" than "
            "FD** — {}. Median noise-free cost after {} rollouts: REINFORCE {:.4g}, FD {:.4g}. "
            "Seeds learned: REINFORCE {} (rollouts {}), FD {} (rollouts {}); the seed saw FD "
            "learn first in its one run and called it not significant.",
            b, c_re < c_fd ? "agrees" : "does not agree", budget, c_re, c_fd, rate_text(re),
            median_iqr(re.rollouts), rate_text(fd), median_iqr(fd.rollouts)));
      }
    }
  }
  if (in.landscape) {
    for (const std::string& b : in.backends) {
      const auto stats = arrow_stats(store, grids[b], b);
      if (stats.empty()) continue;
      bool never_worse_steep = true;
      bool some_better_steep = false;
      std::string numbers;
      std::string noisiest;
      double worst = 2.0;
      for (const auto& [learner, s] : stats) {
        const double steep = s.steep ? static_cast<double>(s.steep_down) / s.steep : kNaN;
        const double flat = s.flat ? static_cast<double>(s.flat_down) / s.flat : kNaN;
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
          !never_worse_steep  ? "does not agree"
          : some_better_steep ? "agrees"
                              : "no difference between steep and flat parts was measured",
          numbers));
      line(
          fmt::format("- **{}, Fig. 4: \"PI² has the noisiest updates\"** — {}: the learner "
                      "with the fewest downhill arrows is {}.",
                      b, noisiest == "pi2" ? "agrees" : "does not agree", noisiest));
    }
  }
  line();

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
