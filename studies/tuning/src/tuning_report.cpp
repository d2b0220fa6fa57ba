// The tuning study's exports and report part.

#include <fmt/format.h>

#include <cmath>
#include <cstdio>

#include "peglab/core/errors.hpp"
#include "peglab/stats/compare.hpp"
#include "peglab/stats/stats.hpp"
#include "peglab/studies/tuning.hpp"

namespace peglab {
namespace {

// (learned, runs) of the reported (phase 2) runs of one (group, engine, learner)
std::pair<int, int> reported(const ResultStore& store, const std::string& group,
                             const std::string& backend, const std::string& learner) {
  const auto rows = store.query(fmt::format(
      "SELECT coalesce(sum(learned), 0), count(*) FROM tuning_runs WHERE phase = 'report' AND "
      "grp = '{}' AND backend = '{}' AND learner = '{}'",
      group, backend, learner));
  return {std::stoi(rows[0][0]), std::stoi(rows[0][1])};
}

}  // namespace

void TuningStudy::export_csv(const ResultStore& store, const std::filesystem::path& csv) const {
  store.export_csv(
      "SELECT grp AS \"group\", policy, backend, learner, phase, setting, value_index, value, "
      "seed, budget, learned, rollouts_to_success, iterations, final_noise_free_cost FROM "
      "tuning_runs ORDER BY grp, backend, learner, phase DESC, value_index, seed",
      (csv / "tuning_runs.csv").string());
  const std::filesystem::path path = csv / "tuning_choices.csv";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw RunError("cannot write '" + path.string() + "'");
  fmt::print(f,
             "group,backend,learner,setting,value,tuning_seeds_learned,tuning_seeds,"
             "mean_rollouts,chosen\n");
  for (const LearningGroup* g : groups_) {
    for (const std::string& b : context_.backends()) {
      for (const TuningGrid& grid : grids_) {
        if (!grid.tunes(g->name)) continue;
        const TuningChoice c = choice(store, *g, b, grid);
        for (std::size_t i = 0; i < grid.values.size(); ++i) {
          fmt::print(f, "{},{},{},{},{},{},{},{},{}\n", g->name, b, grid.learner, grid.key,
                     to_text(grid.values[i]), c.learned[i], seeds_.size(), c.mean_rollouts[i],
                     c.complete && i == c.index ? 1 : 0);
        }
      }
    }
  }
  if (std::fclose(f) != 0) throw RunError("cannot write '" + path.string() + "'");
}

void TuningStudy::report(const ResultStore& store, ReportWriter& out) const {
  std::string seeds;
  for (std::uint64_t s : seeds_) seeds += fmt::format("{}{}", seeds.empty() ? "" : ", ", s);
  out.line("## Tuning: each learner's setting chosen on tuning seeds");
  out.line();
  out.line(fmt::format(
      "The protocol: for each group, engine and learner, every value of the learner's grid "
      "learned on the tuning seeds {} (disjoint from the suite's) within {}; the choice is "
      "the value with the most tuning seeds learned, then the fewest rollouts to success on "
      "average (a run that did not learn counts its whole budget), then the lower median "
      "final cost, then the first in the grid; the chosen value is then learned on the "
      "suite's seeds. Tuned against untuned: the suite's seeds learned with the chosen value "
      "and with the learning group's own setting, and the two-sided Fisher exact test "
      "between them. Data: `csv/tuning_runs.csv`, `csv/tuning_choices.csv`.",
      seeds,
      rollouts_ > 0 ? fmt::format("{} rollouts for every learner", rollouts_)
                    : std::string("the group's budget")));
  out.line();
  for (const LearningGroup* g : groups_) report_group(store, *g, out);
}

void TuningStudy::report_group(const ResultStore& store, const LearningGroup& g,
                               ReportWriter& out) const {
  out.line(fmt::format("### Group {} ({} policy)", g.name, g.base.policy_name));
  out.line();
  out.line(
      "| engine | learner | setting: tuning seeds learned per value | chosen | untuned "
      "(suite seeds) | tuned (suite seeds) | Fisher p |");
  out.line("|---|---|---|---|---|---|---|");
  for (const std::string& b : context_.backends()) {
    const auto sums = LearningStudy::summaries(store, g.name, b);
    for (const TuningGrid& grid : grids_) {
      if (!grid.tunes(g.name)) continue;
      const TuningChoice c = choice(store, g, b, grid);
      std::string cells;
      for (std::size_t i = 0; i < grid.values.size(); ++i) {
        cells += fmt::format("{}{}: {}/{}", cells.empty() ? "" : "; ", to_text(grid.values[i]),
                             c.learned[i], seeds_.size());
      }
      const auto [k, n] = reported(store, g.name, b, grid.learner);
      const auto untuned = sums.find(grid.learner);
      std::string before = "not in the group", p = "–";
      if (untuned != sums.end()) {
        before = fmt::format("{}/{}", untuned->second.learned, untuned->second.seeds);
        if (n > 0) {
          p = p_text(fisher_exact_p(k, n, untuned->second.learned, untuned->second.seeds,
                                    Alternative::two_sided));
        }
      }
      out.line(fmt::format("| {} | {} | {} = {} | {} | {} | {} | {} |", b, grid.learner, grid.key,
                           cells, c.complete ? to_text(grid.values[c.index]) : "–", before,
                           n > 0 ? fmt::format("{}/{}", k, n) : "–", p));
    }
  }
  out.line();
}

}  // namespace peglab
