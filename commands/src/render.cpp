// `peglab render`: the player page (peglab/experiments/player.hpp) of one episode on every
// chosen engine, and optionally a GIF of it.

#include "peglab/commands/render.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include <unistd.h>

#include "command.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/experiments/player.hpp"
#include "peglab/experiments/process.hpp"
#include "peglab/experiments/settings.hpp"

namespace peglab {
namespace {

// --gif, checked before the episodes run (as --out is): not a folder, in a folder that
// exists and can be written (the script writes the GIF and, beside it, its data file)
void check_gif_path(const std::string& gif) {
  std::error_code ec;
  if (std::filesystem::is_directory(gif, ec)) {
    throw InputError("--gif '" + gif + "' is a folder; give a file name");
  }
  const std::filesystem::path folder = std::filesystem::absolute(gif, ec).parent_path();
  if (!std::filesystem::is_directory(folder, ec)) {
    throw InputError("--gif '" + gif + "': its folder '" + folder.string() + "' does not exist");
  }
  if (::access(folder.c_str(), W_OK) != 0) {
    throw InputError("--gif '" + gif + "': cannot write in its folder '" + folder.string() + "'");
  }
}

// render_gif.py: an installed peglab's (<prefix>/share/peglab beside <prefix>/bin), else
// the source tree's this peglab was built from
std::string gif_script() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path installed =
      exe.parent_path().parent_path() / PEGLAB_INSTALLED_GIF_SCRIPT;
  return !ec && std::filesystem::exists(installed) ? installed.string() : PEGLAB_GIF_SCRIPT;
}

}  // namespace

int run_render(const Catalog& catalog, const RenderArgs& args) {
  EpisodeSetup setup =
      resolve_episode_setup(catalog.tasks, catalog.policies, catalog.backends, args.task,
                            args.policy, args.backends, args.sets, "render");
  const TaskEntry& task_entry = *setup.task;
  const PolicyEntry& policy_entry = *setup.policy;
  const std::vector<const BackendEntry*>& backends = setup.backends;
  RunParams& params = setup.params;
  std::error_code ec;
  if (std::filesystem::is_directory(args.out, ec)) {
    throw InputError("--out '" + args.out + "' is a folder; give a file name");
  }
  if (!args.gif.empty()) check_gif_path(args.gif);
  const std::unique_ptr<Task> task = task_entry.make(params.task);
  // opened before the episodes run, so that a bad --out costs nothing
  std::FILE* f = std::fopen(args.out.c_str(), "w");
  if (f == nullptr) {
    throw InputError(
        fmt::format("--out '{}': cannot write this file: {}", args.out, std::strerror(errno)));
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, &std::fclose);

  std::vector<PlayerRun> runs;
  for (const BackendEntry* b : backends) {
    const ParamSet& settings = params.backend(b->name);
    runs.push_back({b->name, [b, &settings] { return b->create(settings); },
                    [&] { return policy_entry.make(params.policy); }});
  }
  std::string data;
  const std::string page =
      player_page(*task, runs, PlayerTitle{args.task, args.policy, args.seed}, &data);
  const bool written = std::fwrite(page.data(), 1, page.size(), f) == page.size();
  closer.release();
  if (std::fclose(f) != 0 || !written) throw RunError("cannot write '" + args.out + "'");
  fmt::print("player: {} ({} engines, task {}, policy {}); open it in a browser\n", args.out,
             backends.size(), args.task, args.policy);
  if (args.gif.empty()) return 0;
  // the GIF: the same data through the figure script (an argument vector, no shell)
  const std::string json = args.gif + ".json";
  std::FILE* j = std::fopen(json.c_str(), "w");
  if (j == nullptr || std::fwrite(data.data(), 1, data.size(), j) != data.size() ||
      std::fclose(j) != 0) {
    throw RunError("cannot write '" + json + "'");
  }
  const std::vector<std::string> argv = {args.python, gif_script(), "--data",
                                         json,        "--gif",      args.gif};
  const int status = run_program(argv, false);
  std::filesystem::remove(json, ec);
  if (status != 0) {
    throw RunError(
        fmt::format("the GIF was not made ({} exited with {}); the player is written. "
                    "Run it yourself: {}",
                    args.python, status, shell_quoted(argv)));
  }
  fmt::print("gif: {}\n", args.gif);
  return 0;
}

CommandSpec render_command() {
  return {"render", "write an HTML player of the same episode on several backends, side by side",
          [](CLI::App& app) -> CommandRun {
            auto args = std::make_shared<RenderArgs>();
            add_episode_options(app, {&args->task, &args->policy, &args->sets, &args->seed});
            add_backends_option(app, args->backends);
            app.add_option("--out", args->out,
                           "the page to write: one self-contained HTML file (no network needed)")
                ->capture_default_str();
            app.add_option("--gif", args->gif,
                           "also an animated GIF of the episode (matplotlib with pillow)");
            app.add_option("--python", args->python, "the Python that makes the GIF")
                ->capture_default_str();
            return [args](CommandContext& c) { return run_render(c.catalog, *args); };
          }};
}

}  // namespace peglab
