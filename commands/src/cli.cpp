// The `peglab` command line: a table of commands (each in its own file, command.hpp), the
// global --plugin option, plugin loading, and the exit statuses.

#include "peglab/commands/cli.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cstdlib>

#include "command.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/plugin/loader.hpp"
#include "peglab/study/messenger.hpp"
#include "peglab/study/suite.hpp"

namespace peglab {

const char* const kSetHelp =
    "table.key=value (repeatable): task.<key> a task parameter, policy.<key> a policy "
    "parameter, <backend>.<key> an engine setting (see `peglab list --params`)";
const char* const kFileSetHelp =
    "table.key=value (repeatable): task.<key>, policy.<key>, <backend>.<key>, or any table of "
    "the file as it spells it: e.g. task.horizon=200, policy.variance=0.01, "
    "learner.reinforce.max_step=0, experiment.max_iterations=5";

const CLI::Validator kSeedCheck(
    [](std::string& text) -> std::string {
      std::uint64_t value = 0;
      const char* end = text.data() + text.size();
      const auto [ptr, ec] = std::from_chars(text.data(), end, value);
      if (text.empty() || ec != std::errc() || ptr != end) {
        return "a seed is an integer in [0, 18446744073709551615], got '" + text + "'";
      }
      return "";
    },
    "UINT64");

void add_episode_options(CLI::App& app, const EpisodeOptions& o) {
  app.add_option("--task", *o.task, "task name")->capture_default_str();
  app.add_option("--policy", *o.policy, "policy name")->capture_default_str();
  app.add_option("--set", *o.sets, kSetHelp)->allow_extra_args(false);
  app.add_option("--seed", *o.seed, "seed of the rollouts' random stream")
      ->check(kSeedCheck)
      ->capture_default_str();
}

std::vector<std::string> comma_items(const std::string& option, const std::string& text) {
  std::vector<std::string> items;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find(',', begin);
    items.push_back(text.substr(begin, end == std::string::npos ? end : end - begin));
    if (items.back().empty()) {
      throw CLI::ValidationError(option, "'" + text + "' has an empty item");
    }
    if (end == std::string::npos) return items;
    begin = end + 1;
  }
}

void add_backends_option(CLI::App& app, std::vector<std::string>& backends) {
  add_list_option(app, "--backends", backends,
                  "comma-separated backends (default: every built backend)");
}

namespace {

// The commands of `peglab`, in the order --help lists them
std::vector<CommandSpec> commands() {
  return {list_command(),   rollout_command(),    compare_command(),    render_command(),
          refine_command(), check_task_command(), robustness_command(), learn_command(),
          suite_command(),  merge_command()};
}

// --plugin's and PEGLAB_PLUGIN_PATH's plugins, before any name is looked up: an entry's
// address is fixed from here on (a command loads its files' plugins itself)
void load_plugins(Catalog& catalog, const std::vector<std::string>& paths) {
  for (const std::string& path : paths) load_plugin(catalog, path, "--plugin");
  if (const char* env = std::getenv("PEGLAB_PLUGIN_PATH"); env != nullptr) {
    load_plugin_path(catalog, env);
  }
}

}  // namespace

int run_cli(int argc, char** argv, Catalog& catalog, Messenger* messenger) {
  CLI::App app{"peglab: model-free policy search on planar contact tasks, on swappable engines"};
  app.require_subcommand(1);
  std::vector<std::string> plugin_paths;
  app.add_option("--plugin", plugin_paths,
                 "load a plugin (shared library) before the command; repeatable. Also loaded: "
                 "every plugin PEGLAB_PLUGIN_PATH names (':'-separated files or folders of "
                 "*.so), and an experiment or suite file's plugins = [...]");
  const std::vector<CommandSpec> specs = commands();
  std::vector<std::pair<CLI::App*, CommandRun>> runs;
  for (const CommandSpec& spec : specs) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.description);
    runs.emplace_back(sub, spec.define(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  std::size_t chosen = 0;
  while (chosen < runs.size() && !runs[chosen].first->parsed()) ++chosen;
  if (chosen == runs.size()) return 2;
  // started by mpirun/srun with more than one process: only a suite is shared out; rank 0
  // speaks for all (a worker's errors reach it as messages)
  const bool distributed = messenger != nullptr && messenger->size() > 1;
  if (distributed && !specs[chosen].distributed) {
    if (messenger->rank() == 0) {
      fmt::print(stderr,
                 "peglab: error: started by an MPI launcher with {} processes: only `peglab "
                 "suite` runs over MPI; start `peglab {}` without mpirun/srun\n",
                 messenger->size(), specs[chosen].name);
    }
    return 2;
  }
  if (distributed) arm_suite_workers();
  CommandContext context{catalog, messenger};
  try {
    load_plugins(catalog, plugin_paths);
    return runs[chosen].second(context);
  } catch (const InputError& e) {
    if (distributed) stop_suite_workers(*messenger);
    fmt::print(stderr, "peglab: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    if (distributed) stop_suite_workers(*messenger);
    fmt::print(stderr, "peglab: failed: {}\n", e.what());
    return 1;
  }
}

}  // namespace peglab
