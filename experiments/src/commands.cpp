#include "peglab/experiments/commands.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>

#include "peglab/core/errors.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/experiments/catalog.hpp"
#include "peglab/experiments/settings.hpp"

namespace peglab {
namespace {

constexpr const char* kSetHelp =
    "key=value: a bare key sets a task parameter, policy.<key> a policy parameter, "
    "<backend>.<key> an engine setting (see `peglab list --params`)";

void print_list(const Catalog& catalog, bool with_params) {
  fmt::print("backends:\n");
  for (const BackendEntry& b : catalog.backends.entries()) {
    fmt::print("  {:<16} {}\n", b.name, b.description);
    if (with_params && b.built) fmt::print("{}", b.default_settings().describe());
  }
  fmt::print("tasks:\n");
  for (const TaskEntry& t : catalog.tasks.entries()) {
    fmt::print("  {:<16} {}\n", t.name, t.description);
    if (with_params) fmt::print("{}", t.default_params().describe());
  }
  fmt::print("policies:\n");
  for (const PolicyEntry& p : catalog.policies.entries()) {
    fmt::print("  {:<16} {}\n", p.name, p.description);
    if (with_params) fmt::print("{}", p.default_params().describe());
  }
}

struct RolloutArgs {
  std::string task = "peg_insertion";
  std::string backend = "box2d";
  std::string policy = "pd";
  std::vector<std::string> sets;
  std::string out;
  std::uint64_t seed = 0;
};

void write_trajectory_csv(const std::string& path, const Trajectory& tr, const EpisodeSpec& ep,
                          const std::vector<std::string>& record_fields) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw RunError("cannot write '" + path + "'");
  std::string header = "step,time,x,y,theta,vx,vy,omega,fx,fy,torque,contacts,max_penetration";
  for (const std::string& field : record_fields) header += "," + field;
  fmt::print(f, "{}\n", header);
  for (int t = 0; t < tr.steps; ++t) {
    const auto ti = static_cast<std::size_t>(t);
    const State& s = tr.states[ti];
    const Action& a = tr.actions[ti];
    fmt::print(f, "{},{},{},{},{},{},{},{},{},{},{},{},{}", t, t * ep.control_period, s[0], s[1],
               s[2], s[3], s[4], s[5], a[0], a[1], a[2], tr.contacts[ti].count,
               tr.contacts[ti].max_penetration);
    const double* r = tr.record(t);
    for (int k = 0; k < tr.record_width; ++k) fmt::print(f, ",{}", r[k]);
    fmt::print(f, "\n");
  }
  if (std::fclose(f) != 0) throw RunError("cannot write '" + path + "'");
}

int run_rollout(const Catalog& catalog, const RolloutArgs& args) {
  const TaskEntry& task_entry = catalog.tasks.at(args.task);
  const BackendEntry& backend_entry = catalog.backends.at(args.backend);
  const PolicyEntry& policy_entry = catalog.policies.at(args.policy);
  RunParams params{task_entry.default_params(), policy_entry.default_params(),
                   backend_entry.default_settings(), backend_entry.name};
  apply_settings(params, args.sets);

  const std::unique_ptr<Task> task = task_entry.make(params.task);
  const std::unique_ptr<Policy> policy = policy_entry.make(params.policy);
  RolloutRunner runner(backend_entry.create(params.backend), *task);
  RandomStream rng(StreamKey{args.seed, 0, 0, 0});
  Trajectory tr;
  const auto start = std::chrono::steady_clock::now();
  runner.run(*policy, rng, tr);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const EpisodeSpec& ep = task->episode();
  const State& s = tr.final_state();
  int max_contacts = 0;
  double max_penetration = 0.0;
  for (int t = 0; t < tr.steps; ++t) {
    max_contacts = std::max(max_contacts, tr.contacts[static_cast<std::size_t>(t)].count);
    max_penetration =
        std::max(max_penetration, tr.contacts[static_cast<std::size_t>(t)].max_penetration);
  }
  fmt::print("task {} on {} with policy {}: {} control steps of {} s, {} substeps each\n",
             task_entry.name, backend_entry.name, policy_entry.name, tr.steps, ep.control_period,
             ep.substeps);
  fmt::print("final pose: x {:.4f} m, y {:.4f} m, theta {:.4f} rad\n", s[0], s[1], s[2]);
  fmt::print("goal distance: {:.4f}\n", task->pose_distance(s));
  fmt::print("cost (seed eq. 3, sum_t ||s_t - g||^2): {:.6g}\n",
             squared_distance_cost(tr, ep.goal));
  fmt::print("contacts: at most {} points, deepest penetration {:.4g} m\n", max_contacts,
             max_penetration);
  fmt::print("wall time: {:.3f} ms ({:.3f} us per physics step)\n", seconds * 1e3,
             seconds * 1e6 / (tr.steps * ep.substeps));
  if (tr.diverged) fmt::print("diverged: true (after control step {})\n", tr.diverged_at);
  fmt::print("success: {}\n", !tr.diverged && task->success(s));
  if (!args.out.empty()) {
    write_trajectory_csv(args.out, tr, ep, policy->record_fields());
    fmt::print("trajectory: {}\n", args.out);
  }
  return 0;
}

}  // namespace

int run_cli(int argc, char** argv) {
  CLI::App app{"peglab: model-free policy search on planar contact tasks, on swappable engines"};
  app.require_subcommand(1);

  bool with_params = false;
  CLI::App* list = app.add_subcommand("list", "list backends, tasks and policies");
  list->add_flag("--params", with_params, "also list every parameter with default and range");

  RolloutArgs rollout_args;
  CLI::App* rollout = app.add_subcommand("rollout", "run one episode and print its outcome");
  rollout->add_option("--task", rollout_args.task, "task name")->capture_default_str();
  rollout->add_option("--backend", rollout_args.backend, "backend name")->capture_default_str();
  rollout->add_option("--policy", rollout_args.policy, "policy name")->capture_default_str();
  rollout->add_option("--set", rollout_args.sets, kSetHelp)->allow_extra_args(false);
  rollout->add_option("--seed", rollout_args.seed, "seed of the rollout's random stream")
      ->capture_default_str();
  rollout->add_option("--out", rollout_args.out,
                      "write the trajectory as CSV: one row per control step t with the state "
                      "at its start, the action, and the contacts at its end");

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

  try {
    const Catalog catalog = builtin_catalog();
    if (list->parsed()) {
      print_list(catalog, with_params);
      return 0;
    }
    if (rollout->parsed()) return run_rollout(catalog, rollout_args);
  } catch (const InputError& e) {
    fmt::print(stderr, "peglab: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "peglab: failed: {}\n", e.what());
    return 1;
  }
  return 2;
}

}  // namespace peglab
