// The disturbance studies' exports, figure and report part.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "peglab/core/errors.hpp"
#include "peglab/experiments/disturbances.hpp"
#include "peglab/stats/compare.hpp"
#include "peglab/stats/stats.hpp"
#include "peglab/studies/disturbance.hpp"

namespace peglab {
namespace {

std::string half_text(double h) {
  return std::isnan(h) ? std::string("above the grid")
         : h == 0.0    ? std::string("below the grid")
                       : fmt::format("{:.3g}", h);
}

double half_of(const std::vector<PooledPoint>& points) {
  std::vector<double> ms, rates;
  for (const PooledPoint& p : points) {
    ms.push_back(p.magnitude);
    rates.push_back(static_cast<double>(p.successes) / p.episodes);
  }
  return half_success_magnitude(ms, rates);
}

}  // namespace

// The rows of the table with one more column, same_policy_as: the smallest seed of the
// same group, engine and learner whose learned theta is bit-identical (the row's own seed
// when no smaller one is). A noise-free learner (FD) learns one policy for every seed, and
// under common random numbers its repeats give the same rows: they count once.
std::string DisturbanceStudy::rows_query() const {
  return fmt::format(
      "SELECT d.*, (SELECT min(o.seed) FROM learning_runs s JOIN learning_runs o ON o.grp = "
      "s.grp AND o.backend = s.backend AND o.learner = s.learner AND o.theta = s.theta WHERE "
      "s.grp = d.grp AND s.backend = d.backend AND s.learner = d.learner AND s.seed = d.seed) "
      "AS same_policy_as FROM {} d",
      table_);
}

std::map<std::string, std::vector<PooledPoint>> DisturbanceStudy::curves(
    const ResultStore& store, const std::string& backend) const {
  std::map<std::string, std::vector<PooledPoint>> out;
  for (const auto& row : store.query(fmt::format(
           "SELECT policy, magnitude, sum(CASE WHEN seed = same_policy_as THEN successes "
           "ELSE 0 END), sum(CASE WHEN seed = same_policy_as THEN samples ELSE 0 END), "
           "sum(seed = same_policy_as), count(*) FROM ({}) WHERE backend = '{}' GROUP BY "
           "policy, magnitude ORDER BY policy, magnitude",
           rows_query(), backend))) {
    out[row[0]].push_back({std::stod(row[1]), std::stoi(row[2]), std::stoi(row[3]),
                           std::stoi(row[4]), std::stoi(row[5])});
  }
  return out;
}

void DisturbanceStudy::export_csv(const ResultStore& store,
                                  const std::filesystem::path& csv) const {
  store.export_csv(
      "SELECT grp AS \"group\", policy, backend, learner, seed, magnitude, samples, "
      "successes, diverged, same_policy_as FROM (" +
          rows_query() + ") ORDER BY grp, backend, learner, seed, magnitude",
      (csv / (table_ + ".csv")).string());
  const std::filesystem::path path = csv / (table_ + "_summary.csv");
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw RunError("cannot write '" + path.string() + "'");
  fmt::print(f,
             "backend,policy,magnitude,policies,runs,successes,episodes,rate,wilson_low,"
             "wilson_high\n");
  for (const std::string& b : context_.backends()) {
    for (const auto& [policy, points] : curves(store, b)) {
      for (const PooledPoint& p : points) {
        const auto [lo, hi] = wilson_interval(p.successes, p.episodes);
        fmt::print(f, "{},{},{},{},{},{},{},{},{},{}\n", b, policy, p.magnitude, p.policies, p.runs,
                   p.successes, p.episodes,
                   p.episodes > 0 ? static_cast<double>(p.successes) / p.episodes : 0.0, lo, hi);
      }
    }
  }
  if (std::fclose(f) != 0) throw RunError("cannot write '" + path.string() + "'");
}

std::vector<FigureSpec> DisturbanceStudy::figures(const ResultStore&) const {
  return {{table_ + ".png",
           "success_against_magnitude",
           {table_, noise_ ? "noise" : "pushes"},
           noise_ ? "section 6: success of the learned policies under the [stability] execution "
                    "noise, against its σ"
                  : "section 6: success of the learned policies under the [robustness] "
                    "disturbances, against their magnitude"}};
}

// "very unstable": already the grid's smallest noise above zero halves success
std::optional<Finding> DisturbanceStudy::claim_unstable(
    const std::string& backend, const std::string& policy,
    const std::vector<PooledPoint>& points) const {
  const auto small = std::find_if(points.begin(), points.end(),
                                  [](const PooledPoint& p) { return p.magnitude > 0; });
  if (small == points.end()) return std::nullopt;
  const Comparison c = reversed(compare_rate_to(small->successes, small->episodes, 0.5));
  Finding f;
  f.claim = "section 6: \"the learned policies are very unstable\"";
  f.engine = backend;
  f.scope = policy + " policy";
  f.test = fmt::format(
      "success at the grid's smallest noise σ = {:g} N below one half (one-sided exact "
      "binomial test on the pooled episodes)",
      small->magnitude);
  f.p_for = c.p_for;
  f.p_against = c.p_against;
  const auto [lo, hi] = wilson_interval(small->successes, small->episodes);
  f.effect = fmt::format("{}/{} succeed [Wilson {:.2f}, {:.2f}]; 50% at σ = {}", small->successes,
                         small->episodes, lo, hi, half_text(half_of(points)));
  f.sample = fmt::format("{} episodes", small->episodes);
  f.to_decide = sample_to_decide(c.needed, "episodes", kSingleTestLevel);
  return f;
}

void DisturbanceStudy::report(const ResultStore& store, ReportWriter& out) const {
  out.line(noise_ ? "## Stability under execution noise (the seed's section 6)"
                  : "## Robustness to pushes (the seed's section 6)");
  out.line();
  out.line(fmt::format(
      "Learned policies (every learned run of the groups in [{}]) rerun on their own engine, "
      "noise-free, under {}. Success per magnitude pooled over the distinct learned policies of "
      "one policy kind, with its Wilson 95% interval: runs of one group, engine and learner with "
      "a bit-identical learned θ count once (a noise-free learner, FD, learns one policy for "
      "every seed, and every episode's draws are common to all policies, so its repeats are not "
      "new trials; \"policies\" says how many distinct, of how many learned runs). The 50% "
      "magnitude is where the pooled rate falls to one half (linear between magnitudes). Data: "
      "`csv/{}.csv` (every run, `same_policy_as` the seed a repeat repeats), "
      "`csv/{}_summary.csv` (the pooled curves).",
      table_, describe_disturbances(spec_), table_, table_));
  out.line();
  out.line(
      "| engine | policy | policies (learned runs) | magnitude: successes / episodes [Wilson "
      "95%] | 50% at |");
  out.line("|---|---|---|---|---|");
  std::vector<Finding> unstable;
  for (const std::string& b : context_.backends()) {
    for (const auto& [policy, points] : curves(store, b)) {
      std::string cells;
      for (const PooledPoint& p : points) {
        const auto [lo, hi] = wilson_interval(p.successes, p.episodes);
        cells += fmt::format("{}{:g}: {}/{} [{:.2f}, {:.2f}]", cells.empty() ? "" : "; ",
                             p.magnitude, p.successes, p.episodes, lo, hi);
      }
      out.line(fmt::format("| {} | {} | {} ({}) | {} | {} |", b, policy, points.front().policies,
                           points.front().runs, cells, half_text(half_of(points))));
      if (!noise_) continue;
      if (auto f = claim_unstable(b, policy, points)) unstable.push_back(std::move(*f));
    }
  }
  out.claims(std::move(unstable));
  out.line();
  const FigureSpec fig = figures(store).front();
  out.figure(fig.file, fig.caption);
}

}  // namespace peglab
