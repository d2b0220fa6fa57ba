#include "peglab/commands/learn.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "command.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/experiments/learning.hpp"
#include "peglab/experiments/plugins.hpp"
#include "peglab/experiments/settings.hpp"

namespace peglab {

int run_learn(const Catalog& catalog, const LearnArgs& args) {
  ExperimentFile file = ExperimentFile::load(args.experiment);
  apply_experiment_sets(file, catalog, args.sets);
  LearningProblem problem =
      load_learning_problem(catalog, file, {args.backend, args.learner, args.seed});
  if (args.jobs) problem.jobs = *args.jobs;
  if (args.check) {
    fmt::print("{}: ok ({} on {} with {}, {} parameters)\n", args.experiment, problem.task_name,
               problem.backend_name, problem.learner_name, problem.initial.size());
    return 0;
  }

  // --out is made and opened before any rollout, so a bad path costs nothing
  std::error_code ec;
  if (std::filesystem::exists(args.out, ec) && !std::filesystem::is_directory(args.out, ec)) {
    throw InputError("--out '" + args.out + "' exists and is not a folder");
  }
  std::filesystem::create_directories(args.out, ec);
  if (ec) {
    throw InputError("--out '" + args.out + "': cannot create the folder: " + ec.message());
  }
  const std::string csv_path = (std::filesystem::path(args.out) / "learn.csv").string();
  std::FILE* csv = std::fopen(csv_path.c_str(), "w");
  if (csv == nullptr) {
    throw InputError(
        fmt::format("--out '{}': cannot write {}: {}", args.out, csv_path, std::strerror(errno)));
  }
  std::string header = "iteration,rollouts,batch_mean_cost,excluded,noise_free_cost,success";
  for (Eigen::Index i = 0; i < problem.initial.size(); ++i) header += fmt::format(",theta_{}", i);
  fmt::print(csv, "{}\n", header);

  fmt::print(
      "learning {} on {} with {} over the {} policy ({} parameters), seed {}, {} thread(s)\n",
      problem.task_name, problem.backend_name, problem.learner_name, problem.policy_name,
      problem.initial.size(), problem.seed, problem.jobs);
  fmt::print("{:>9} {:>9} {:>14} {:>16} {:>8}\n", "iteration", "rollouts", "batch mean cost",
             "noise-free cost", "success");
  const LearningResult result = run_learning(problem, [&](const IterationRecord& r) {
    fmt::print("{:>9} {:>9} {:>14.6g} {:>16.6g} {:>8}\n", r.iteration, r.rollouts,
               r.batch_mean_cost, r.noise_free_cost, r.success);
    if (r.excluded > 0) fmt::print("  {} rollout(s) diverged and were excluded\n", r.excluded);
    std::string row = fmt::format("{},{},{},{},{},{}", r.iteration, r.rollouts, r.batch_mean_cost,
                                  r.excluded, r.noise_free_cost, r.success ? 1 : 0);
    for (Eigen::Index i = 0; i < r.theta.size(); ++i) row += fmt::format(",{}", r.theta[i]);
    fmt::print(csv, "{}\n", row);
    std::fflush(csv);  // a record is on disk as soon as it exists
  });
  if (std::fclose(csv) != 0) throw RunError("cannot write '" + csv_path + "'");
  const int iterations = result.records.empty() ? 0 : result.records.back().iteration;
  if (result.learned && problem.stop_when_learned) {
    fmt::print("task learned after {} iterations and {} rollouts\n", iterations, result.rollouts);
  } else if (result.learned) {
    fmt::print(
        "task first learned after {} iterations and {} rollouts; ran {} iterations ({} rollouts), "
        "last noise-free cost {:.6g}, success {}\n",
        result.first_success()->iteration, result.first_success()->rollouts, iterations,
        result.rollouts, result.records.back().noise_free_cost, result.records.back().success);
  } else {
    fmt::print("not learned within {} iterations ({} rollouts); last noise-free cost {:.6g}\n",
               problem.max_iterations, result.rollouts,
               result.records.empty() ? 0.0 : result.records.back().noise_free_cost);
  }
  fmt::print("records: {}\n", csv_path);
  return 0;
}

CommandSpec learn_command() {
  return {"learn",
          "learn a policy as an experiment file says; one line and one CSV row per iteration",
          [](CLI::App& app) -> CommandRun {
            auto args = std::make_shared<LearnArgs>();
            app.add_option("experiment", args->experiment, "experiment file (TOML)")->required();
            app.add_option("--backend", args->backend, "overrides [experiment] backend");
            app.add_option("--learner", args->learner,
                           "overrides [experiment] learner (peglab list: learners, or a "
                           "plugin's)");
            app.add_option("--seed", args->seed, "overrides [experiment] seed")->check(kSeedCheck);
            app.add_option("--set", args->sets, kFileSetHelp);
            app.add_option("--jobs", args->jobs,
                           "threads for a batch's rollouts (results do not depend on it)")
                ->check(CLI::Range(1, 256));
            app.add_option("--out", args->out, "directory for learn.csv")->capture_default_str();
            app.add_flag("--check", args->check,
                         "check the experiment file and the options, print ok; runs and writes "
                         "nothing");
            return [args](CommandContext& c) {
              load_experiment_plugins(c.catalog, args->experiment, args->sets);
              return run_learn(c.catalog, *args);
            };
          }};
}

}  // namespace peglab
