// `peglab refine`: the same episode on every engine over a ladder of physics steps.

#include "peglab/commands/refine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <thread>

#include "command.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/experiments/settings.hpp"

namespace peglab {

int run_refine(const Catalog& catalog, const RefineArgs& args) {
  EpisodeSetup setup =
      resolve_episode_setup(catalog.tasks, catalog.policies, catalog.backends, args.task,
                            args.policy, args.backends, args.sets, "refine on");
  const TaskEntry& task_entry = *setup.task;
  const PolicyEntry& policy_entry = *setup.policy;
  const std::vector<const BackendEntry*>& backends = setup.backends;
  RunParams& params = setup.params;
  std::vector<std::string> names;
  for (const BackendEntry* b : backends) names.push_back(b->name);
  if (args.samples > 0 && !(args.perturb > 0.0)) {
    throw InputError("--samples needs --perturb EPS > 0 (the size of the start perturbation)");
  }
  if (args.perturb > 0.0 && args.samples < 1) {
    throw InputError("--perturb needs --samples N >= 1 (perturbed reruns per step)");
  }
  RefinementSettings settings;
  settings.substeps = args.substeps;
  settings.tolerance = args.tolerance;
  settings.perturbation = args.perturb;
  settings.samples = args.samples;
  settings.jobs = args.jobs > 0
                      ? args.jobs
                      : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  try {
    validate_refinement(settings);
  } catch (const InputError& e) {
    throw InputError(std::string("--substeps, --tolerance, --perturb or --samples: ") + e.what());
  }
  std::FILE* csv = nullptr;
  if (!args.out.empty()) {  // before any work: a bad path fails now
    csv = std::fopen(args.out.c_str(), "w");
    if (csv == nullptr) throw InputError("--out '" + args.out + "': cannot write this file");
  }
  const std::shared_ptr<const Task> task = task_entry.make(params.task);
  const EpisodeSpec& ep = task->episode();

  const EpisodeRunner run = [&](const std::string& backend, int substeps, double eps, int sample) {
    RolloutRunner runner(ladder_world(catalog.backends.at(backend).create(params.backend(backend)),
                                      eps, args.seed, substeps, sample),
                         *task, substeps);
    const std::unique_ptr<Policy> policy = policy_entry.make(params.policy);
    RandomStream rng(StreamKey{args.seed, 0, 0, 0});
    StudyEpisode e;
    runner.run(*policy, rng, e.trajectory);
    e.success = !e.trajectory.diverged && task->success(e.trajectory);
    return e;
  };
  const RefinementStudy study =
      run_refinement(names, settings, run, ep.control_period, ep.clearance);
  fmt::print(
      "task {} with policy {}: {} control steps of {} s; the physics step refined from {} "
      "to {} substeps per control step\n",
      task_entry.name, policy_entry.name, ep.horizon, ep.control_period, settings.substeps.front(),
      settings.substeps.back());
  fmt::print("{}", describe_study(study));
  if (csv != nullptr) {
    fmt::print(csv, "{}", study_csv(study));
    if (std::fclose(csv) != 0) throw RunError("cannot write '" + args.out + "'");
    fmt::print("ladders: {}\n", args.out);
  }
  return 0;
}

CommandSpec refine_command() {
  return {"refine",
          "the same episode on every engine over a ladder of physics steps: where each converges",
          [](CLI::App& app) -> CommandRun {
            auto args = std::make_shared<RefineArgs>();
            add_episode_options(app, {&args->task, &args->policy, &args->sets, &args->seed});
            add_backends_option(app, args->backends);
            // each in [1, kMaxSubsteps] and increasing: validate_refinement, before any work
            add_list_option(app, "--substeps", args->substeps,
                            "comma-separated physics substeps per control step, increasing; the "
                            "last is the reference (default 1,2,4,...,256)");
            app.add_option("--tolerance", args->tolerance,
                           "largest pose deviation [m, rad] from the finest run that counts as "
                           "converged")
                ->check(CLI::Range(0.0, 1e3))
                ->capture_default_str();
            app.add_option("--perturb", args->perturb,
                           "size eps of start perturbations [m, rad]: each dynamic body's x, y, "
                           "theta moved uniformly in [-eps, eps]")
                ->check(CLI::Range(0.0, 1.0));
            app.add_option("--samples", args->samples, "perturbed reruns per physics step")
                ->check(CLI::Range(0, 10000));
            app.add_option("--jobs", args->jobs, "episodes in parallel (default: one per core)")
                ->check(CLI::Range(1, 256));
            app.add_option("--out", args->out,
                           "write one CSV row per engine and physics step (the ladder tables)");
            return [args](CommandContext& c) { return run_refine(c.catalog, *args); };
          }};
}

}  // namespace peglab
