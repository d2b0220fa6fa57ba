#include "peglab/commands/check_task.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "command.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/core/scene_recorder.hpp"
#include "peglab/experiments/settings.hpp"

namespace peglab {
namespace {

// Bit for bit: observations, recorded bodies, actions and contacts of every step
bool identical(const Trajectory& a, const Trajectory& b) {
  if (a.steps != b.steps || a.diverged != b.diverged || a.body_count != b.body_count) return false;
  for (int t = 0; t <= a.steps; ++t) {
    const auto ti = static_cast<std::size_t>(t);
    if (a.states[ti] != b.states[ti]) return false;
    for (int i = 0; i < a.body_count; ++i) {
      if (a.body(t, i) != b.body(t, i)) return false;
    }
    if (t == a.steps) break;
    if (a.actions[ti] != b.actions[ti] || a.contacts[ti].count != b.contacts[ti].count ||
        a.contacts[ti].max_penetration != b.contacts[ti].max_penetration) {
      return false;
    }
  }
  return true;
}

// What is wrong with one rollout, "" if nothing
std::string rollout_problem(const Trajectory& tr, const EpisodeSpec& ep) {
  if (tr.diverged) {
    return fmt::format("the rollout diverged after control step {} (state {} outside the bounds)",
                       tr.diverged_at, tr.steps);
  }
  if (tr.steps != ep.horizon) {
    return fmt::format("the rollout stopped after {} of {} control steps", tr.steps, ep.horizon);
  }
  for (int t = 0; t <= tr.steps; ++t) {
    if (!tr.states[static_cast<std::size_t>(t)].allFinite()) {
      return fmt::format("a non-finite state at control step {}", t);
    }
  }
  return "";
}

// One check's line: ok, or FAIL with the problem (counted)
struct Checks {
  int failures = 0;
  void report(const std::string& what, const std::string& problem) {
    if (problem.empty()) {
      fmt::print("  ok    {}\n", what);
    } else {
      fmt::print("  FAIL  {}: {}\n", what, problem);
      ++failures;
    }
  }
};

// A dynamic body that is neither actuated nor tracked moves unseen: it is not recorded and
// the divergence guard does not watch it (a warning: a task may mean it, e.g. clutter)
void warn_untracked(const std::vector<BodyDef>& bodies, const std::vector<BodyId>& recorded) {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].type != BodyType::dynamic) continue;
    const bool seen =
        std::any_of(recorded.begin(), recorded.end(), [&](BodyId id) { return id.index == i; });
    if (!seen) {
      fmt::print(
          "  warn  dynamic body '{}' is neither actuated nor tracked: it is not recorded and "
          "the divergence guard does not watch it (name it in the task's tracked_bodies())\n",
          bodies[i].name);
    }
  }
}

// The scene once: a dynamic actuated body, unique names, the tracked bodies, the start
bool check_scene(const Task& task, Checks& checks) {
  const EpisodeSpec& ep = task.episode();
  SceneRecorder scene;
  try {
    const BodyId actuated = task.build(scene);
    const std::vector<BodyId> recorded = check_task_scene(task, scene.bodies, actuated);
    std::string tracked;
    for (std::size_t i = 1; i < recorded.size(); ++i) {
      tracked += (i > 1 ? ", '" : ", tracked '") + scene.bodies[recorded[i].index].name + "'";
    }
    checks.report(fmt::format("scene: {} body(ies), actuated '{}'{}, {} control steps of {} s x "
                              "{} substeps",
                              scene.bodies.size(), scene.bodies[actuated.index].name, tracked,
                              ep.horizon, ep.control_period, ep.substeps),
                  "");
    warn_untracked(scene.bodies, recorded);
    return true;
  } catch (const std::exception& e) {
    checks.report("scene", e.what());
    return false;
  }
}

// The first rollout's checks: to the horizon, finite, a sound cost
void check_rollout(const Task& task, const std::string& backend, const Trajectory& first,
                   Checks& checks) {
  const EpisodeSpec& ep = task.episode();
  const std::string problem = rollout_problem(first, ep);
  const State& end = first.final_state();
  int max_contacts = 0;
  for (int t = 0; t < first.steps; ++t) {
    max_contacts = std::max(max_contacts, first.contacts[static_cast<std::size_t>(t)].count);
  }
  checks.report(
      fmt::format("{}: a rollout to the horizon, finite (moved {:.3g} m, at most {} "
                  "contacts, success {})",
                  backend, std::hypot(end[0] - ep.initial_state[0], end[1] - ep.initial_state[1]),
                  max_contacts, problem.empty() && task.success(first)),
      problem);
  if (!problem.empty()) return;
  try {  // the cost a learner would see: declared terms must be sound
    const double cost = reported_cost(task, first);
    checks.report(fmt::format("{}: cost {:.6g} ({})", backend, cost,
                              task.state_cost(first, 0) ? "the task's declared state cost"
                                                        : "the seed's eq. 2-3"),
                  "");
  } catch (const std::exception& e) {
    checks.report(backend + ": the task's state cost", e.what());
  }
}

// On one engine: the rollout, a rerun after reset and one on a fresh world, bit-identical
void check_backend(const Task& task, const BackendEntry& b, const EpisodeSetup& setup,
                   std::uint64_t seed, Checks& checks) {
  const ParamSet& settings = setup.params.backend(b.name);
  try {
    auto run_once = [&](RolloutRunner& runner, Trajectory& tr) {
      const std::unique_ptr<Policy> policy = setup.policy->make(setup.params.policy);
      RandomStream rng(StreamKey{seed, 0, 0, 0});
      runner.run(*policy, rng, tr);
    };
    RolloutRunner runner(b.create(settings), task);
    Trajectory first, again, fresh;
    run_once(runner, first);
    check_rollout(task, b.name, first, checks);
    run_once(runner, again);
    checks.report(
        b.name + ": rerun on the same world (after reset) bit-identical",
        identical(first, again) ? "" : "the rerun differs: reset() does not restore the start");
    RolloutRunner other(b.create(settings), task);
    run_once(other, fresh);
    checks.report(b.name + ": rerun on a fresh world bit-identical",
                  identical(first, fresh) ? "" : "a fresh world gives another trajectory");
  } catch (const std::exception& e) {
    checks.report(b.name, e.what());
  }
}

}  // namespace

int run_check_task(const Catalog& catalog, const CheckTaskArgs& args) {
  const EpisodeSetup setup =
      resolve_episode_setup(catalog.tasks, catalog.policies, catalog.backends, args.task,
                            args.policy, args.backends, args.sets, "check on");
  fmt::print("check-task {} (origin: {}) with policy {}, seed {}\n", setup.task->name,
             catalog.tasks.origin(setup.task->name), setup.policy->name, args.seed);
  Checks checks;
  std::unique_ptr<Task> task;
  try {
    task = setup.task->make(setup.params.task);
    if (!task) throw RunError("make() returned no task");
  } catch (const std::exception& e) {
    checks.report("make the task from its parameters", e.what());
    return 1;
  }
  if (!check_scene(*task, checks)) return 1;
  for (const BackendEntry* b : setup.backends) check_backend(*task, *b, setup, args.seed, checks);
  fmt::print("{}\n", checks.failures == 0
                         ? "check-task: ok"
                         : fmt::format("check-task: {} check(s) failed", checks.failures));
  return checks.failures == 0 ? 0 : 1;
}

CommandSpec check_task_command() {
  return {
      "check-task",
      "a task's conformance check: its scene, then a finite, reproducible rollout on every "
      "engine",
      [](CLI::App& app) -> CommandRun {
        auto args = std::make_shared<CheckTaskArgs>();
        app.add_option("task", args->task, "task name (peglab list)")->required();
        add_backends_option(app, args->backends);
        app.add_option("--policy", args->policy, "policy of the rollouts")->capture_default_str();
        app.add_option("--set", args->sets, kSetHelp)->allow_extra_args(false);
        app.add_option("--seed", args->seed, "seed of the rollouts' random stream")
            ->check(kSeedCheck)
            ->capture_default_str();
        return [args](CommandContext& c) { return run_check_task(c.catalog, *args); };
      }};
}

}  // namespace peglab
