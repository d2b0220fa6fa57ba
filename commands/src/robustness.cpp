// `peglab robustness`: a policy under the pushes of an experiment file's [disturbance].

#include "peglab/commands/robustness.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>

#include "command.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/experiments/disturbances.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/experiments/learning.hpp"
#include "peglab/experiments/plugins.hpp"
#include "peglab/experiments/settings.hpp"
#include "peglab/stats/stats.hpp"

namespace peglab {

namespace {

// theta: the file's initial one, or --theta's numbers (as many, all finite)
Eigen::VectorXd theta_of(const LearningProblem& problem, const RobustnessArgs& args) {
  Eigen::VectorXd theta = problem.initial;
  if (args.theta.empty()) return theta;
  if (static_cast<Eigen::Index>(args.theta.size()) != theta.size()) {
    throw InputError(fmt::format("--theta: the {} policy of '{}' has {} parameters, got {}",
                                 problem.policy_name, args.experiment, theta.size(),
                                 args.theta.size()));
  }
  for (std::size_t i = 0; i < args.theta.size(); ++i) {
    if (!std::isfinite(args.theta[i])) throw InputError("--theta: numbers must be finite");
    theta[static_cast<Eigen::Index>(i)] = args.theta[i];
  }
  return theta;
}

// One engine's curve: every magnitude's count printed (and written to csv if given), then
// the 50% magnitude
void print_engine(const LearningProblem& problem, const BackendEntry& b, const DisturbanceSpec& s,
                  const Eigen::VectorXd& theta, std::FILE* csv) {
  std::vector<DisturbedCount> counts(s.magnitudes.size());
  // one world per magnitude; each count is a sum over samples, so the order is free
  tbb::parallel_for(std::size_t{0}, s.magnitudes.size(), [&](std::size_t i) {
    ProblemRollouts rollouts(problem, &b);
    counts[i] = count_disturbed(rollouts, s, s.magnitudes[i], theta, problem.seed);
  });
  fmt::print("{}:\n  {:>10} {:>9} {:>18} {:>9}\n", b.name, "magnitude", "success", "Wilson 95%",
             "diverged");
  std::vector<double> rates;
  for (std::size_t i = 0; i < s.magnitudes.size(); ++i) {
    const auto [lo, hi] = wilson_interval(counts[i].successes, s.samples);
    rates.push_back(static_cast<double>(counts[i].successes) / s.samples);
    fmt::print("  {:>10.4g} {:>5}/{:<3} [{:.3f}, {:.3f}] {:>9}\n", s.magnitudes[i],
               counts[i].successes, s.samples, lo, hi, counts[i].diverged);
    if (csv != nullptr) {
      fmt::print(csv, "{},{},{},{},{},{},{}\n", b.name, s.magnitudes[i], s.samples,
                 counts[i].successes, counts[i].diverged, lo, hi);
    }
  }
  const double half = half_success_magnitude(s.magnitudes, rates);
  if (std::isnan(half)) {
    fmt::print("  50% success: above the grid (still more than half at {:.4g})\n",
               s.magnitudes.back());
  } else if (half == 0.0) {
    fmt::print("  50% success: below the grid (less than half at {:.4g})\n", s.magnitudes.front());
  } else {
    fmt::print("  50% success at magnitude {:.4g}\n", half);
  }
}

}  // namespace

int run_robustness(const Catalog& catalog, const RobustnessArgs& args) {
  ExperimentFile file = ExperimentFile::load(args.experiment);
  apply_experiment_sets(file, catalog, args.sets);
  const auto spec = load_disturbance_spec(file);
  if (!spec) {
    throw InputError(args.experiment +
                     ": no [disturbance] table: say what pushes to apply (docs/disturbances.md)");
  }
  const LearningProblem problem = load_learning_problem(catalog, file, {});
  const Eigen::VectorXd theta = theta_of(problem, args);
  const std::vector<const BackendEntry*> backends =
      chosen_backends(catalog.backends, args.backends, "push on");
  std::FILE* csv = nullptr;
  if (!args.out.empty()) {
    csv = std::fopen(args.out.c_str(), "w");
    if (csv == nullptr) throw InputError("--out '" + args.out + "': cannot write this file");
  }
  if (args.check) {
    if (csv != nullptr) std::fclose(csv);
    fmt::print("{}: ok ({} magnitudes x {} samples on {} engine(s))\n", args.experiment,
               spec->magnitudes.size(), spec->samples, backends.size());
    return 0;
  }
  if (csv != nullptr) {
    fmt::print(csv, "backend,magnitude,samples,successes,diverged,wilson_low,wilson_high\n");
  }
  fmt::print("robustness of the {} policy of '{}' on task {}, theta ({}):\n  {}\n",
             problem.policy_name, args.experiment, problem.task_name, fmt::join(theta, ", "),
             describe_disturbances(*spec));
  for (const BackendEntry* b : backends) print_engine(problem, *b, *spec, theta, csv);
  if (csv != nullptr) {
    if (std::fclose(csv) != 0) throw RunError("cannot write '" + args.out + "'");
    fmt::print("table: {}\n", args.out);
  }
  return 0;
}

CommandSpec robustness_command() {
  return {"robustness",
          "a policy under the pushes of an experiment file's [disturbance]: success rate against "
          "magnitude on every engine, with Wilson intervals and the 50%-success magnitude",
          [](CLI::App& app) -> CommandRun {
            auto args = std::make_shared<RobustnessArgs>();
            app.add_option("experiment", args->experiment, "experiment file with [disturbance]")
                ->required();
            add_backends_option(app, args->backends);
            add_list_option(app, "--theta", args->theta,
                            "comma-separated policy parameters (default: the file's initial "
                            "theta), e.g. a learned theta from learn.csv");
            app.add_option("--set", args->sets, kFileSetHelp);
            app.add_option("--out", args->out, "write the table as CSV");
            app.add_flag("--check", args->check, "check the file and options, run nothing");
            return [args](CommandContext& c) {
              load_experiment_plugins(c.catalog, args->experiment, args->sets);
              return run_robustness(c.catalog, *args);
            };
          }};
}

}  // namespace peglab
