#include "peglab/experiments/render.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

#include "peglab/core/errors.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/core/scene_recorder.hpp"
#include "peglab/experiments/process.hpp"
#include "peglab/experiments/settings.hpp"
#include "player_page.hpp"

namespace peglab {
namespace {

// JSON has no NaN or infinity: a diverged body's pose is written as null
std::string number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

// a JSON string literal of a name (names are identifiers, but quote what needs it)
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '<') {  // never "</script>" inside the page's script
      out += "\\u003c";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// One panel's episode: every body's pose at each instant and the contacts after each
// control step, run with the same runner loop as `peglab rollout`
std::string engine_json(const Task& task, const PlayerRun& run, std::uint64_t seed,
                        std::size_t body_count) {
  RolloutRunner runner(run.make_world(), task);
  const std::unique_ptr<Policy> policy = run.make_policy();
  RandomStream rng(StreamKey{seed, 0, 0, 0});
  Trajectory tr;
  World& world = runner.world();
  std::vector<ContactPoint> points;
  std::string frames = "[", contacts = "[[]";
  // the rollout's own loop; at each instant every body, after each control step (t > 0)
  // also the contact points
  runner.run(*policy, rng, tr, [&](int t) {
    frames += t > 0 ? ",[" : "[";
    for (std::size_t i = 0; i < body_count; ++i) {
      const Pose p = world.pose(BodyId{static_cast<std::uint32_t>(i)});
      frames +=
          fmt::format("{}{},{},{}", i > 0 ? "," : "", number(p.x), number(p.y), number(p.theta));
    }
    frames += "]";
    if (t == 0) return;
    world.contacts(points);
    contacts += ",[";
    for (std::size_t k = 0; k < points.size(); ++k) {
      const ContactPoint& c = points[k];
      contacts += fmt::format("{}[{},{},{},{}]", k > 0 ? "," : "", number(c.point.x),
                              number(c.point.y), number(c.normal.x), number(c.normal.y));
    }
    contacts += "]";
  });
  frames += "]";
  contacts += "]";
  const bool success = !tr.diverged && task.success(tr);
  return fmt::format(
      R"({{"name":{},"steps":{},"success":{},"diverged":{},"diverged_at":{},"frames":{},)"
      R"("contacts":{}}})",
      quoted(run.label), tr.steps, success, tr.diverged, tr.diverged_at, frames, contacts);
}

// render_gif.py: an installed peglab's (<prefix>/share/peglab beside <prefix>/bin), else
// the source tree's this peglab was built from
std::string gif_script() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path installed =
      exe.parent_path().parent_path() / PEGLAB_INSTALLED_GIF_SCRIPT;
  return !ec && std::filesystem::exists(installed) ? installed.string() : PEGLAB_GIF_SCRIPT;
}

}  // namespace

std::string player_page(const Task& task, const std::vector<PlayerRun>& runs,
                        const PlayerTitle& title, std::string* data_json) {
  // the scene: every body, its role and size (moving bodies are drawn from the frames)
  SceneRecorder scene;
  const BodyId actuated = task.build(scene);
  const std::vector<BodyId> recorded = check_task_scene(task, scene.bodies, actuated);
  std::string bodies = "[";
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
    const BodyDef& b = scene.bodies[i];
    const BodyId id{static_cast<std::uint32_t>(i)};
    const char* role = b.type == BodyType::fixed ? "fixed"
                       : id == actuated          ? "actuated"
                       : std::find(recorded.begin(), recorded.end(), id) != recorded.end()
                           ? "tracked"
                           : "dynamic";
    bodies += fmt::format(R"({}{{"name":{},"half_width":{},"half_height":{},"role":"{}"}})",
                          i > 0 ? "," : "", quoted(b.name), b.shape.half_width, b.shape.half_height,
                          role);
  }
  bodies += "]";
  std::string engines = "[";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (i > 0) engines += ",";
    engines += engine_json(task, runs[i], title.seed, scene.bodies.size());
  }
  engines += "]";
  const EpisodeSpec& ep = task.episode();
  const std::string data = fmt::format(
      R"({{"task":{},"policy":{},"seed":{},"control_period":{},"substeps":{},"bodies":{},)"
      R"("engines":{}}})",
      quoted(title.task), quoted(title.policy), title.seed, ep.control_period, ep.substeps, bodies,
      engines);
  std::string page = kPlayerPage;
  const std::string marker = "PEGLAB_PLAYER_DATA";
  page.replace(page.find(marker), marker.size(), data);
  if (data_json != nullptr) *data_json = data;
  return page;
}

int run_render(const Catalog& catalog, const RenderArgs& args) {
  EpisodeSetup setup =
      resolve_episode_setup(catalog.tasks, catalog.policies, catalog.backends, args.task,
                            args.policy, args.backends, args.sets, "render");
  const TaskEntry& task_entry = *setup.task;
  const PolicyEntry& policy_entry = *setup.policy;
  const std::vector<const BackendEntry*>& backends = setup.backends;
  RunParams& params = setup.params;
  std::error_code ec;
  if (std::filesystem::is_directory(args.out, ec)) {
    throw InputError("--out '" + args.out + "' is a folder; give a file name");
  }
  const std::unique_ptr<Task> task = task_entry.make(params.task);
  // opened before the episodes run, so that a bad --out costs nothing
  std::FILE* f = std::fopen(args.out.c_str(), "w");
  if (f == nullptr) {
    throw InputError(
        fmt::format("--out '{}': cannot write this file: {}", args.out, std::strerror(errno)));
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, &std::fclose);

  std::vector<PlayerRun> runs;
  for (const BackendEntry* b : backends) {
    const ParamSet& settings = params.backend(b->name);
    runs.push_back({b->name, [b, &settings] { return b->create(settings); },
                    [&] { return policy_entry.make(params.policy); }});
  }
  std::string data;
  const std::string page =
      player_page(*task, runs, PlayerTitle{args.task, args.policy, args.seed}, &data);
  const bool written = std::fwrite(page.data(), 1, page.size(), f) == page.size();
  closer.release();
  if (std::fclose(f) != 0 || !written) throw RunError("cannot write '" + args.out + "'");
  fmt::print("player: {} ({} engines, task {}, policy {}); open it in a browser\n", args.out,
             backends.size(), args.task, args.policy);
  if (args.gif.empty()) return 0;
  // the GIF: the same data through the figure script (an argument vector, no shell)
  const std::string json = args.gif + ".json";
  std::FILE* j = std::fopen(json.c_str(), "w");
  if (j == nullptr || std::fwrite(data.data(), 1, data.size(), j) != data.size() ||
      std::fclose(j) != 0) {
    throw RunError("cannot write '" + json + "'");
  }
  const std::vector<std::string> argv = {args.python, gif_script(), "--data",
                                         json,        "--gif",      args.gif};
  const int status = run_program(argv, false);
  std::filesystem::remove(json, ec);
  if (status != 0) {
    throw RunError(
        fmt::format("the GIF was not made ({} exited with {}); the player is written. "
                    "Run it yourself: {}",
                    args.python, status, shell_quoted(argv)));
  }
  fmt::print("gif: {}\n", args.gif);
  return 0;
}

}  // namespace peglab
