// `peglab rollout`: one episode and its outcome.

#include "peglab/commands/rollout.hpp"

#include <fmt/format.h>

#include "command.hpp"
#include "episode.hpp"
#include "peglab/experiments/settings.hpp"

namespace peglab {

int run_rollout(const Catalog& catalog, const RolloutArgs& args) {
  EpisodeSetup setup =
      resolve_episode_setup(catalog.tasks, catalog.policies, catalog.backends, args.task,
                            args.policy, {args.backend}, args.sets, "run on");
  const TaskEntry& task_entry = *setup.task;
  const BackendEntry& backend_entry = *setup.backends.front();
  const PolicyEntry& policy_entry = *setup.policy;
  RunParams& params = setup.params;

  const std::unique_ptr<Task> task = task_entry.make(params.task);
  std::FILE* out = args.out.empty() ? nullptr : open_for_writing(args.out);
  const EpisodeOutcome o = run_episode(*task, policy_entry, params.policy, backend_entry,
                                       params.backend(backend_entry.name), args.seed, 1);
  const EpisodeSpec& ep = task->episode();
  const Trajectory& tr = o.trajectory;
  const State& s = tr.final_state();
  fmt::print("task {} on {} with policy {}: {} control steps of {} s, {} substeps each\n",
             task_entry.name, backend_entry.name, policy_entry.name, tr.steps, ep.control_period,
             ep.substeps);
  fmt::print("final {}: x {:.4f} m, y {:.4f} m, theta {:.4f} rad\n",
             tr.body_count > 1 ? "observation" : "pose", s[0], s[1], s[2]);
  fmt::print("goal distance: {:.4f}\n", task->pose_distance(s));
  fmt::print("{}: {:.6g}\n",
             task->state_cost(tr, 0) ? "cost (the task's state cost, summed over the steps)"
                                     : "cost (seed eq. 3, sum_t ||s_t - g||^2)",
             o.cost);
  if (tr.body_count > 1) {
    for (int i = 0; i < tr.body_count; ++i) {
      const State& b = tr.body(tr.steps, i);
      fmt::print("final pose of {} '{}': x {:.4f} m, y {:.4f} m, theta {:.4f} rad\n",
                 i == 0 ? "the actuated body" : "tracked body", o.recorded_bodies[i], b[0], b[1],
                 b[2]);
    }
  }
  fmt::print("contacts: at most {} points, deepest penetration {:.4g} m\n", o.max_contacts,
             o.max_penetration);
  fmt::print("wall time: {:.3f} us per physics step\n", o.seconds_per_physics_step * 1e6);
  if (tr.diverged) fmt::print("diverged: true (after control step {})\n", tr.diverged_at);
  if (ep.clearance > 0.0) {
    fmt::print("largest travel in one physics step: {:.3g} m ({:.0f}% of the clearance {:.3g} m)\n",
               o.step_travel, 100.0 * o.step_travel / ep.clearance, ep.clearance);
  }
  if (o.unresolved(ep)) {
    fmt::print(
        "resolved: false (the physics step is too coarse for this episode's speeds; the "
        "outcome may be the step's: check it with `peglab refine`)\n");
  }
  fmt::print("success: {}\n", o.success);
  if (out != nullptr) {
    fmt::print(out, "{}\n", header_with("", o.recorded_bodies, o.record_fields));
    write_trajectory_rows(out, "", tr, ep);
    close_written(out, args.out);
    fmt::print("trajectory: {}\n", args.out);
  }
  return 0;
}

CommandSpec rollout_command() {
  return {"rollout", "run one episode and print its outcome", [](CLI::App& app) -> CommandRun {
            auto args = std::make_shared<RolloutArgs>();
            add_episode_options(app, {&args->task, &args->policy, &args->sets, &args->seed});
            app.add_option("--backend", args->backend, "backend name")->capture_default_str();
            app.add_option("--out", args->out,
                           "write the trajectory as CSV: one row per control step t with the "
                           "state at its start, the action, and the contacts at its end");
            return [args](CommandContext& c) { return run_rollout(c.catalog, *args); };
          }};
}

}  // namespace peglab
