#include "peglab/experiments/player.hpp"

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

}  // namespace peglab
