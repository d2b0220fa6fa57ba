// The filmstrip study's exports (poses, the scene's geometry), its player and report part.

#include <fmt/format.h>

#include <cstdio>

#include "peglab/core/errors.hpp"
#include "peglab/core/scene_recorder.hpp"
#include "peglab/experiments/player.hpp"
#include "peglab/studies/filmstrip.hpp"
#include "peglab/studies/learning.hpp"

namespace peglab {
namespace {

constexpr const char* kPlayer = "players/learned.html";

// The fixed bodies where they are, and the actuated one (at the origin) for its size
void write_geometry(const Task& task, const std::filesystem::path& path) {
  SceneRecorder recorder;
  const BodyId actuated = task.build(recorder);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw RunError("cannot write '" + path.string() + "'");
  fmt::print(f, "name,cx,cy,half_width,half_height,angle\n");
  for (std::size_t i = 0; i < recorder.bodies.size(); ++i) {
    const BodyDef& b = recorder.bodies[i];
    if (i == actuated.index) {
      fmt::print(f, "{},0,0,{},{},0\n", b.name, b.shape.half_width, b.shape.half_height);
    } else {
      fmt::print(f, "{},{},{},{},{},{}\n", b.name, b.pose.x, b.pose.y, b.shape.half_width,
                 b.shape.half_height, b.pose.theta);
    }
  }
  if (std::fclose(f) != 0) throw RunError("cannot write '" + path.string() + "'");
}

}  // namespace

void FilmstripStudy::export_csv(const ResultStore& store, const std::filesystem::path& csv) const {
  store.export_csv(
      "SELECT backend, step, x, y, theta, diverged FROM filmstrip ORDER BY backend, step",
      (csv / "filmstrip.csv").string());
  write_geometry(*group_.base.task, csv / "geometry.csv");
}

// players/learned.html: on each engine the policy Fig. 1 draws (its own learned one), side
// by side in one rollout player (docs/command-line.md "Watching an episode"); none when no engine
// learned
void FilmstripStudy::write_files(const ResultStore& store, const std::filesystem::path& out) const {
  struct Panel {
    std::string backend;
    Shown run;
    LearningProblem problem;
  };
  std::vector<Panel> panels;  // kept alive while the page is made
  for (const std::string& backend : context_.backends()) {
    Shown r = shown_run(store, backend);
    if (r.learner.empty()) continue;
    LearningProblem problem = with_learner(group_.base, *group_.experiment, r.learner);
    panels.push_back({backend, std::move(r), std::move(problem)});
  }
  if (panels.empty()) return;
  std::vector<PlayerRun> runs;
  for (const Panel& p : panels) {
    const BackendEntry& backend = context_.catalog().backends.at(p.backend);
    runs.push_back({fmt::format("{} ({}, seed {})", p.backend, p.run.learner, p.run.seed),
                    [&p, &backend] { return backend.create(p.problem.settings_for(backend.name)); },
                    [&p] { return make_problem_policy(p.problem, p.run.theta, true); }});
  }
  const std::string page =
      player_page(*group_.base.task, runs,
                  PlayerTitle{group_.base.task_name, group_.base.policy_name + " as learned", 0});
  std::filesystem::create_directories(out / "players");
  const std::filesystem::path path = out / kPlayer;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr || std::fwrite(page.data(), 1, page.size(), f) != page.size() ||
      std::fclose(f) != 0) {
    throw RunError("cannot write '" + path.string() + "'");
  }
}

std::vector<FigureSpec> FilmstripStudy::figures(const ResultStore&) const {
  return {{"fig1_filmstrip.png",
           "filmstrip",
           {actuated_name()},
           "Fig. 1: a learned, successful insertion on each engine"}};
}

void FilmstripStudy::report(const ResultStore& store, ReportWriter& out) const {
  out.line(fmt::format("## A learned episode on each engine (Fig. 1, group {})", group_.name));
  out.line();
  std::string shown;
  for (const std::string& b : context_.backends()) {
    const Shown r = shown_run(store, b);
    shown += fmt::format(
        "{}{}: {}", shown.empty() ? "" : "; ", b,
        r.learner.empty() ? "nothing learned" : fmt::format("{}, seed {}", r.learner, r.seed));
  }
  out.line(
      fmt::format("The first learned run of group {} on each engine (by the learner "
                  "preference, lowest seed first), replayed noise-free: {}. Data: "
                  "`csv/filmstrip.csv`, `csv/geometry.csv`.",
                  group_.name, shown));
  out.line();
  const FigureSpec fig = figures(store).front();
  out.figure(fig.file, fig.caption);
  if (out.exists(kPlayer)) {
    out.line(
        fmt::format("Player: [{}]({}) plays the policy of Fig. 1 on each engine (its own "
                    "learned one, noise-free) side by side, with the contacts; open it in a "
                    "browser (one self-contained page, no network).",
                    kPlayer, kPlayer));
    out.line();
  }
}

}  // namespace peglab
