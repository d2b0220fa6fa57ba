// `peglab suite` and `peglab merge`: the command-line side of the suite runner
// (peglab/study/suite.hpp).

#include <charconv>

#include "command.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/experiments/plugins.hpp"
#include "peglab/study/messenger.hpp"
#include "peglab/study/suite.hpp"

namespace peglab {
namespace {

// --shard K/N with 1 <= K <= N <= 100000
const CLI::Validator kShardCheck(
    [](std::string& text) -> std::string {
      const auto slash = text.find('/');
      int k = 0, n = 0;
      const char* end = text.data() + text.size();
      const bool ok =
          slash != std::string::npos &&
          std::from_chars(text.data(), text.data() + slash, k).ptr == text.data() + slash &&
          std::from_chars(text.data() + slash + 1, end, n).ptr == end && k >= 1 && n >= 1 &&
          k <= n && n <= 100000 && slash > 0 && slash + 1 < text.size();
      return ok ? "" : "a shard is K/N with 1 <= K <= N <= 100000, got '" + text + "'";
    },
    "K/N");

struct SuiteCommand {
  SuiteArgs args;
  std::string shard;
};

// Loads the suite's plugins; on an MPI worker a failure is the coordinator's to report
void load_plugins(CommandContext& c, SuiteArgs& args) {
  const bool worker = c.messenger != nullptr && c.messenger->size() > 1 && c.messenger->rank() != 0;
  try {
    load_suite_plugins(c.catalog, args.file);
  } catch (const std::exception& e) {
    if (!worker) throw;
    args.worker_failure = e.what();
    args.worker_failure_is_input = dynamic_cast<const InputError*>(&e) != nullptr;
  }
}

}  // namespace

CommandSpec suite_command() {
  CommandSpec spec;
  spec.name = "suite";
  spec.description =
      "every unit of work a suite file's studies ask for, then CSV exports, figures and "
      "report.md; started by mpirun or srun with N processes, rank 0 coordinates and writes, "
      "the others run units (docs/mpi.md)";
  spec.distributed = true;
  spec.define = [](CLI::App& app) -> CommandRun {
    auto cmd = std::make_shared<SuiteCommand>();
    SuiteArgs& a = cmd->args;
    app.add_option("suite_file", a.file, "suite file (TOML)")->required();
    app.add_option("--out", a.out, "results directory")->capture_default_str();
    app.add_option("--jobs", a.jobs,
                   "units in parallel (default: one per core; under MPI: on each worker, "
                   "default 1)")
        ->check(CLI::Range(1, 256));
    app.add_flag("--check", a.check,
                 "check the suite file and every input its studies name, print ok; runs and "
                 "writes nothing");
    app.add_flag("--plan", a.plan,
                 "print the units that need no other unit's result as CSV (key, kind, unit_id, "
                 "expected_cost in physics steps) and how many depend on them; runs and writes "
                 "nothing");
    app.add_flag("--resume", a.resume, "keep the finished units in --out and do only the others");
    app.add_option("--plots", a.plot_script,
                   "the figure driver (default: peglab's plot_suite.py, installed or in the "
                   "source tree)");
    app.add_option("--python", a.python, "Python with matplotlib for the figures")
        ->capture_default_str();
    app.add_option("--shard", cmd->shard,
                   "K/N: run only the K-th of N shares of the independent units into --out; "
                   "`peglab merge` combines the shards and finishes the suite")
        ->check(kShardCheck);
    return [cmd](CommandContext& c) {
      SuiteArgs args = cmd->args;
      const bool distributed = c.messenger != nullptr && c.messenger->size() > 1;
      // --check and --plan under an MPI launcher: rank 0 alone answers
      if (distributed && (args.check || args.plan) && c.messenger->rank() != 0) return 0;
      load_plugins(c, args);
      if (!cmd->shard.empty()) {
        const auto slash = cmd->shard.find('/');
        args.shard_index = std::stoi(cmd->shard.substr(0, slash));
        args.shard_count = std::stoi(cmd->shard.substr(slash + 1));
      }
      if (distributed && !args.check && !args.plan) args.messenger = c.messenger;
      return run_suite(c.catalog, args);
    };
  };
  return spec;
}

CommandSpec merge_command() {
  return {"merge",
          "combine suite shards (suite --shard K/N) into one store, then finish the suite "
          "there: the dependent units, CSV exports, figures, report",
          [](CLI::App& app) -> CommandRun {
            auto args = std::make_shared<MergeArgs>();
            app.add_option("out", args->out, "results folder of the whole suite")->required();
            app.add_option("shards", args->shards, "the shards' --out folders")->required();
            app.add_option("--suite", args->suite_file,
                           "the suite file (default: the path the shards recorded)");
            app.add_option("--jobs", args->jobs, "units in parallel (default: one per core)")
                ->check(CLI::Range(1, 256));
            app.add_option("--plots", args->plot_script, "the figure driver (as for suite)");
            app.add_option("--python", args->python, "Python with matplotlib for the figures")
                ->capture_default_str();
            return [args](CommandContext& c) { return run_merge(c.catalog, *args); };
          }};
}

}  // namespace peglab
