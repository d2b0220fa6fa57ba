#pragma once
// Inside the command line (not installed): what one command of `peglab` is. Each command's
// file defines its subcommand's options, bound to its own arguments, and how it runs;
// cli.cpp lists them in one table. A new command is one file and one line there.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "peglab/plugin/catalog.hpp"

namespace peglab {

class Messenger;

struct CommandContext {
  Catalog& catalog;
  Messenger* messenger = nullptr;  ///< set when an MPI launcher started this process
};

/// Runs the parsed command: its exit status (InputError and RunError are the caller's).
using CommandRun = std::function<int(CommandContext&)>;

struct CommandSpec {
  std::string name;
  std::string description;  ///< one line, for --help
  /// Adds the command's options to its subcommand and returns what runs it once parsed
  std::function<CommandRun(CLI::App& subcommand)> define;
  /// Whether it may run when an MPI launcher started several processes (only `suite`)
  bool distributed = false;
};

CommandSpec list_command();
CommandSpec rollout_command();
CommandSpec compare_command();
CommandSpec render_command();
CommandSpec refine_command();
CommandSpec check_task_command();
CommandSpec robustness_command();
CommandSpec learn_command();
CommandSpec suite_command();
CommandSpec merge_command();

/// The options every episode command shares: --task, --backend(s), --policy, --set, --seed.
struct EpisodeOptions {
  std::string* task;
  std::string* policy;
  std::vector<std::string>* sets;
  std::uint64_t* seed;
};
void add_episode_options(CLI::App& app, const EpisodeOptions& options);
/// --backends: comma-separated, default every built one.
void add_backends_option(CLI::App& app, std::vector<std::string>& backends);

/// The items of a comma-separated option value; an empty item ("4,,8", "4,8,") is a
/// CLI::ValidationError naming the option (CLI11's own delimiter drops it silently).
std::vector<std::string> comma_items(const std::string& option, const std::string& text);

/// A comma-separated list option (--substeps 4,8,16, --theta 0.1,-0.2): every item
/// converted to T or refused, empty items refused (comma_items). Ranges are the caller's.
template <class T>
CLI::Option* add_list_option(CLI::App& app, const std::string& name, std::vector<T>& out,
                             const std::string& help) {
  return app
      .add_option_function<std::string>(
          name,
          [&out, name](const std::string& text) {
            out.clear();
            for (const std::string& item : comma_items(name, text)) {
              T value{};
              if (!CLI::detail::lexical_cast(item, value)) {
                throw CLI::ConversionError("'" + item + "' in '" + text + "'", name);
              }
              out.push_back(value);
            }
          },
          help)
      ->type_name("LIST");
}

/// A seed is a non-negative 64-bit integer: CLI11 alone would read "-1" as 2^64 - 1.
extern const CLI::Validator kSeedCheck;
/// --set's help: the one grammar (peglab/experiments/settings.hpp).
extern const char* const kSetHelp;
extern const char* const kFileSetHelp;

}  // namespace peglab
