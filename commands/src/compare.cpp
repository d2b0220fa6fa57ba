// `peglab compare`: the same episode on several engines, side by side.

#include "peglab/commands/compare.hpp"

#include <fmt/format.h>

#include <cmath>

#include "command.hpp"
#include "episode.hpp"
#include "peglab/experiments/settings.hpp"

namespace peglab {

int run_compare(const Catalog& catalog, const CompareArgs& args) {
  EpisodeSetup setup =
      resolve_episode_setup(catalog.tasks, catalog.policies, catalog.backends, args.task,
                            args.policy, args.backends, args.sets, "compare");
  const TaskEntry& task_entry = *setup.task;
  const PolicyEntry& policy_entry = *setup.policy;
  const std::vector<const BackendEntry*>& backends = setup.backends;
  RunParams& params = setup.params;
  const std::unique_ptr<Task> task = task_entry.make(params.task);
  const EpisodeSpec& ep = task->episode();
  std::FILE* out = args.out.empty() ? nullptr : open_for_writing(args.out);

  std::vector<EpisodeOutcome> outcomes;
  for (const BackendEntry* b : backends) {
    outcomes.push_back(run_episode(*task, policy_entry, params.policy, *b, params.backend(b->name),
                                   args.seed, args.repeats));
  }

  fmt::print("task {} with policy {}: {} control steps of {} s, {} substeps each\n",
             task_entry.name, policy_entry.name, ep.horizon, ep.control_period, ep.substeps);
  fmt::print("{:<8} {:>9} {:>9} {:>9} {:>8} {:>11} {:>8} {:>11} {:>9} {:>9} {:>9} {:>9}\n",
             "backend", "x [m]", "y [m]", "theta", "success", "cost", "contacts", "max pen [m]",
             "us/step", "max |dx|", "max |dy|", "max |dth|");
  const Trajectory& reference = outcomes.front().trajectory;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const EpisodeOutcome& o = outcomes[i];
    const State& s = o.trajectory.final_state();
    double dx = 0.0, dy = 0.0, dth = 0.0;
    const int common = std::min(reference.steps, o.trajectory.steps);
    for (int t = 0; t <= common; ++t) {
      const auto ti = static_cast<std::size_t>(t);
      const State d = o.trajectory.states[ti] - reference.states[ti];
      dx = std::max(dx, std::abs(d[0]));
      dy = std::max(dy, std::abs(d[1]));
      dth = std::max(dth, std::abs(d[2]));
    }
    fmt::print(
        "{:<8} {:>9.4f} {:>9.4f} {:>9.4f} {:>8} {:>11.6g} {:>8} {:>11.3g} {:>9.3f} {:>9.3g} "
        "{:>9.3g} {:>9.3g}{}\n",
        backends[i]->name, s[0], s[1], s[2], o.success ? "true" : "false", o.cost, o.max_contacts,
        o.max_penetration, o.seconds_per_physics_step * 1e6, dx, dy, dth,
        o.trajectory.diverged ? "  (diverged)" : (o.unresolved(ep) ? "  (unresolved)" : ""));
  }
  fmt::print(
      "contacts: most contact points at once; us/step: fastest of {} runs; "
      "max |d*|: largest difference from {} over the episode; unresolved: the body covers "
      "more than the task's clearance in one physics step (check with `peglab refine`)\n",
      args.repeats, backends.front()->name);
  if (out != nullptr) {
    fmt::print(
        out, "{}\n",
        header_with("backend,", outcomes.front().recorded_bodies, outcomes.front().record_fields));
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      write_trajectory_rows(out, backends[i]->name + ",", outcomes[i].trajectory, ep);
    }
    close_written(out, args.out);
    fmt::print("trajectories: {}\n", args.out);
  }
  return 0;
}

CommandSpec compare_command() {
  return {"compare", "run the same episode on several backends, side by side",
          [](CLI::App& app) -> CommandRun {
            auto args = std::make_shared<CompareArgs>();
            add_episode_options(app, {&args->task, &args->policy, &args->sets, &args->seed});
            add_backends_option(app, args->backends);
            app.add_option("--repeats", args->repeats, "runs per backend for the wall time")
                ->check(CLI::Range(1, 1000))
                ->capture_default_str();
            app.add_option("--out", args->out,
                           "write every trajectory to one CSV with a leading backend column");
            return [args](CommandContext& c) { return run_compare(c.catalog, *args); };
          }};
}

}  // namespace peglab
