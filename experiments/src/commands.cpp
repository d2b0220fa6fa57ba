#include "peglab/experiments/commands.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>

#include "distributed_suite.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/experiments/check_task.hpp"
#include "peglab/experiments/learn.hpp"
#include "peglab/experiments/learning.hpp"
#include "peglab/experiments/messenger.hpp"
#include "peglab/experiments/plugins.hpp"
#include "peglab/experiments/refine.hpp"
#include "peglab/experiments/render.hpp"
#include "peglab/experiments/robustness.hpp"
#include "peglab/experiments/settings.hpp"
#include "peglab/experiments/suite.hpp"
#include "peglab/plugin/loader.hpp"

namespace peglab {
namespace {

constexpr const char* kSetHelp =
    "key=value: a bare key sets a task parameter, policy.<key> a policy parameter, "
    "<backend>.<key> an engine setting (see `peglab list --params`)";

constexpr const char* kTrajectoryColumns =
    "step,time,x,y,theta,vx,vy,omega,fx,fy,torque,contacts,max_penetration";

// The columns of each recorded body (<name>_x .. <name>_omega) after the observation's,
// written only for a task that records more than its actuated body
std::string body_columns(const std::vector<std::string>& recorded) {
  std::string columns;
  if (recorded.size() < 2) return columns;
  for (const std::string& name : recorded) {
    for (const char* q : {"x", "y", "theta", "vx", "vy", "omega"}) columns += "," + name + "_" + q;
  }
  return columns;
}

// One row per control step; prefix (e.g. "box2d,") starts every row when not empty. The
// state columns are the observation (the actuated body's state unless the task says
// otherwise), then, for a task with tracked bodies, every recorded body's state.
void write_trajectory_rows(std::FILE* f, const std::string& prefix, const Trajectory& tr,
                           const EpisodeSpec& ep) {
  for (int t = 0; t < tr.steps; ++t) {
    const auto ti = static_cast<std::size_t>(t);
    const State& s = tr.states[ti];
    const Action& a = tr.actions[ti];
    fmt::print(f, "{}{},{},{},{},{},{},{},{},{},{},{},{},{}", prefix, t, t * ep.control_period,
               s[0], s[1], s[2], s[3], s[4], s[5], a[0], a[1], a[2], tr.contacts[ti].count,
               tr.contacts[ti].max_penetration);
    if (tr.body_count > 1) {
      for (int i = 0; i < tr.body_count; ++i) {
        const State& b = tr.body(t, i);
        fmt::print(f, ",{},{},{},{},{},{}", b[0], b[1], b[2], b[3], b[4], b[5]);
      }
    }
    const double* r = tr.record(t);
    for (int k = 0; k < tr.record_width; ++k) fmt::print(f, ",{}", r[k]);
    fmt::print(f, "\n");
  }
}

// Opened before the episode runs, so that a bad --out costs nothing
std::FILE* open_for_writing(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError("--out '" + path + "' is a folder; give a file name");
  }
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    throw InputError(
        fmt::format("--out '{}': cannot write this file: {}", path, std::strerror(errno)));
  }
  return f;
}

// A seed is a non-negative 64-bit integer: CLI11 alone would read "-1" as 2^64 - 1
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

void close_written(std::FILE* f, const std::string& path) {
  if (std::fclose(f) != 0) throw RunError("cannot write '" + path + "'");
}

std::string header_with(const std::string& first, const std::vector<std::string>& recorded,
                        const std::vector<std::string>& fields) {
  std::string header = first + kTrajectoryColumns + body_columns(recorded);
  for (const std::string& field : fields) header += "," + field;
  return header;
}

struct EpisodeOutcome {
  Trajectory trajectory;
  bool success = false;
  double cost = 0.0;
  int max_contacts = 0;
  double max_penetration = 0.0;
  double seconds_per_physics_step = 0.0;  // fastest of the repeats
  double step_travel = 0.0;               // [m] largest distance covered in one physics step
  std::vector<std::string> record_fields;
  std::vector<std::string> recorded_bodies;  // names: the actuated body, then the tracked

  /// The rule for an outcome the physics step cannot be trusted with: somewhere the
  /// controlled body covers more than the task's clearance in one physics step, so which
  /// contacts happen is decided by the step's size (a 1 s step can "insert" on Box2D).
  bool unresolved(const EpisodeSpec& ep) const {
    return ep.clearance > 0.0 && step_travel > ep.clearance;
  }
};

// Runs the same episode `repeats` times on one world (reset each time); keeps the first
// trajectory and the fastest wall time. Every repeat must be identical (exact reset).
EpisodeOutcome run_episode(const Task& task, const PolicyEntry& policy_entry,
                           const ParamSet& policy_params, const BackendEntry& backend,
                           const ParamSet& settings, std::uint64_t seed, int repeats) {
  RolloutRunner runner(backend.create(settings), task);
  EpisodeOutcome out;
  const EpisodeSpec& ep = task.episode();
  double best = std::numeric_limits<double>::infinity();
  Trajectory scratch;
  for (int r = 0; r < repeats; ++r) {
    const std::unique_ptr<Policy> policy = policy_entry.make(policy_params);
    RandomStream rng(StreamKey{seed, 0, 0, 0});
    Trajectory& tr = r == 0 ? out.trajectory : scratch;
    const auto start = std::chrono::steady_clock::now();
    runner.run(*policy, rng, tr);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::min(best, seconds / (tr.steps * ep.substeps));
    if (r == 0) out.record_fields = policy->record_fields();
  }
  const Trajectory& tr = out.trajectory;
  out.seconds_per_physics_step = best;
  out.success = !tr.diverged && task.success(tr);
  out.cost = reported_cost(task, tr);
  for (int t = 0; t < tr.steps; ++t) {
    const ContactSummary& c = tr.contacts[static_cast<std::size_t>(t)];
    out.max_contacts = std::max(out.max_contacts, c.count);
    out.max_penetration = std::max(out.max_penetration, c.max_penetration);
  }
  for (int t = 0; t <= tr.steps; ++t) {  // speeds at the control steps x the physics step
    for (int i = 0; i < tr.body_count; ++i) {
      const State& st = tr.body(t, i);
      out.step_travel = std::max(out.step_travel, std::hypot(st[3], st[4]) * ep.physics_dt());
    }
  }
  out.recorded_bodies = recorded_body_names(task);
  return out;
}

}  // namespace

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

// Where an entry came from, for `peglab list`: built in, or the plugin's path
template <class Entry>
std::string origin_note(const Registry<Entry>& registry, const Entry& e) {
  const std::string origin = registry.origin(e.name);
  return origin == Registry<Entry>::kBuiltIn ? std::string() : "  [" + origin + "]";
}

void print_list(const Catalog& catalog, bool with_params) {
  fmt::print("backends:\n");
  for (const BackendEntry& b : catalog.backends.entries()) {
    fmt::print("  {:<16} {}{}\n", b.name, b.description, origin_note(catalog.backends, b));
    if (with_params && b.built) fmt::print("{}", b.default_settings().describe());
  }
  fmt::print("tasks:\n");
  for (const TaskEntry& t : catalog.tasks.entries()) {
    fmt::print("  {:<16} {}{}\n", t.name, t.description, origin_note(catalog.tasks, t));
    if (with_params) fmt::print("{}", t.default_params().describe());
  }
  fmt::print("policies:\n");
  for (const PolicyEntry& p : catalog.policies.entries()) {
    fmt::print("  {:<16} {}{}\n", p.name, p.description, origin_note(catalog.policies, p));
    if (with_params) fmt::print("{}", p.default_params().describe());
  }
  fmt::print("learners (experiment files' [learner.<name>]):\n");
  for (const LearnerEntry& l : catalog.learners.entries()) {
    fmt::print("  {:<16} {}{}\n", l.name, l.description, origin_note(catalog.learners, l));
    if (with_params) fmt::print("{}", l.default_params().describe());
  }
  if (catalog.plugins.empty()) {
    fmt::print("plugins: none loaded (entries above are built in)\n");
  } else {
    fmt::print("plugins (entries from one are marked [plugin PATH]; the others are built in):\n");
    for (const PluginRecord& r : catalog.plugins) {
      fmt::print("  {}\n    sha256 {}, named by {}\n", r.path, r.sha256, r.named_by);
    }
  }
}

int run_cli(int argc, char** argv, Catalog& catalog, Messenger* messenger) {
  CLI::App app{"peglab: model-free policy search on planar contact tasks, on swappable engines"};
  app.require_subcommand(1);
  std::vector<std::string> plugin_paths;
  app.add_option("--plugin", plugin_paths,
                 "load a plugin (shared library) before the command; repeatable. Also loaded: "
                 "every plugin PEGLAB_PLUGIN_PATH names (':'-separated files or folders of "
                 "*.so), and an experiment or suite file's plugins = [...]");

  bool with_params = false;
  CLI::App* list = app.add_subcommand("list", "list backends, tasks, policies and learners");
  list->add_flag("--params", with_params, "also list every parameter with default and range");

  RolloutArgs rollout_args;
  CLI::App* rollout = app.add_subcommand("rollout", "run one episode and print its outcome");
  rollout->add_option("--task", rollout_args.task, "task name")->capture_default_str();
  rollout->add_option("--backend", rollout_args.backend, "backend name")->capture_default_str();
  rollout->add_option("--policy", rollout_args.policy, "policy name")->capture_default_str();
  rollout->add_option("--set", rollout_args.sets, kSetHelp)->allow_extra_args(false);
  rollout->add_option("--seed", rollout_args.seed, "seed of the rollout's random stream")
      ->check(kSeedCheck)
      ->capture_default_str();
  rollout->add_option("--out", rollout_args.out,
                      "write the trajectory as CSV: one row per control step t with the state "
                      "at its start, the action, and the contacts at its end");

  CompareArgs compare_args;
  CLI::App* compare =
      app.add_subcommand("compare", "run the same episode on several backends, side by side");
  compare->add_option("--task", compare_args.task, "task name")->capture_default_str();
  compare
      ->add_option("--backends", compare_args.backends,
                   "comma-separated backends (default: every built backend)")
      ->delimiter(',');
  compare->add_option("--policy", compare_args.policy, "policy name")->capture_default_str();
  compare->add_option("--set", compare_args.sets, kSetHelp)->allow_extra_args(false);
  compare->add_option("--seed", compare_args.seed, "seed of the rollouts' random stream")
      ->check(kSeedCheck)
      ->capture_default_str();
  compare->add_option("--repeats", compare_args.repeats, "runs per backend for the wall time")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  compare->add_option("--out", compare_args.out,
                      "write every trajectory to one CSV with a leading backend column");

  RenderArgs render_args;
  CLI::App* render = app.add_subcommand(
      "render", "write an HTML player of the same episode on several backends, side by side");
  render->add_option("--task", render_args.task, "task name")->capture_default_str();
  render
      ->add_option("--backends", render_args.backends,
                   "comma-separated backends (default: every built backend)")
      ->delimiter(',');
  render->add_option("--policy", render_args.policy, "policy name")->capture_default_str();
  render->add_option("--set", render_args.sets, kSetHelp)->allow_extra_args(false);
  render->add_option("--seed", render_args.seed, "seed of the rollouts' random stream")
      ->check(kSeedCheck)
      ->capture_default_str();
  render
      ->add_option("--out", render_args.out,
                   "the page to write: one self-contained HTML file (no network needed)")
      ->capture_default_str();
  render->add_option("--gif", render_args.gif,
                     "also an animated GIF of the episode (matplotlib with pillow)");
  render->add_option("--python", render_args.python, "the Python that makes the GIF")
      ->capture_default_str();

  RefineArgs refine_args;
  CLI::App* refine = app.add_subcommand(
      "refine",
      "the same episode on every engine over a ladder of physics steps: where each converges");
  refine->add_option("--task", refine_args.task, "task name")->capture_default_str();
  refine
      ->add_option("--backends", refine_args.backends,
                   "comma-separated backends (default: every built backend)")
      ->delimiter(',');
  refine->add_option("--policy", refine_args.policy, "policy name")->capture_default_str();
  refine->add_option("--set", refine_args.sets, kSetHelp)->allow_extra_args(false);
  refine->add_option("--seed", refine_args.seed, "seed of the rollouts' random stream")
      ->check(kSeedCheck)
      ->capture_default_str();
  refine
      ->add_option("--substeps", refine_args.substeps,
                   "comma-separated physics substeps per control step, increasing; the last is "
                   "the reference (default 1,2,4,...,256)")
      ->delimiter(',')
      ->check(CLI::Range(1, 100000));
  refine
      ->add_option("--tolerance", refine_args.tolerance,
                   "largest pose deviation [m, rad] from the finest run that counts as converged")
      ->check(CLI::Range(0.0, 1e3))
      ->capture_default_str();
  refine
      ->add_option("--perturb", refine_args.perturb,
                   "size eps of start perturbations [m, rad]: each dynamic body's x, y, theta "
                   "moved uniformly in [-eps, eps]")
      ->check(CLI::Range(0.0, 1.0));
  refine->add_option("--samples", refine_args.samples, "perturbed reruns per physics step")
      ->check(CLI::Range(0, 10000));
  refine->add_option("--jobs", refine_args.jobs, "episodes in parallel (default: one per core)")
      ->check(CLI::Range(1, 256));
  refine->add_option("--out", refine_args.out,
                     "write one CSV row per engine and physics step (the ladder tables)");

  CheckTaskArgs check_args;
  CLI::App* check_task = app.add_subcommand(
      "check-task",
      "a task's conformance check: its scene, then a finite, reproducible rollout on every engine");
  check_task->add_option("task", check_args.task, "task name (peglab list)")->required();
  check_task
      ->add_option("--backends", check_args.backends,
                   "comma-separated backends (default: every built backend)")
      ->delimiter(',');
  check_task->add_option("--policy", check_args.policy, "policy of the rollouts")
      ->capture_default_str();
  check_task->add_option("--set", check_args.sets, kSetHelp)->allow_extra_args(false);
  check_task->add_option("--seed", check_args.seed, "seed of the rollouts' random stream")
      ->check(kSeedCheck)
      ->capture_default_str();

  RobustnessArgs robust_args;
  CLI::App* robust = app.add_subcommand(
      "robustness",
      "a policy under the pushes of an experiment file's [disturbance]: success rate against "
      "magnitude on every engine, with Wilson intervals and the 50%-success magnitude");
  robust->add_option("experiment", robust_args.experiment, "experiment file with [disturbance]")
      ->required();
  robust
      ->add_option("--backends", robust_args.backends,
                   "comma-separated backends (default: every built backend)")
      ->delimiter(',');
  robust
      ->add_option("--theta", robust_args.theta,
                   "comma-separated policy parameters (default: the file's initial theta), e.g. "
                   "a learned theta from learn.csv")
      ->delimiter(',');
  robust->add_option("--set", robust_args.sets, "table.key=value, as if the file said it");
  robust->add_option("--out", robust_args.out, "write the table as CSV");
  robust->add_flag("--check", robust_args.check, "check the file and options, run nothing");

  LearnArgs learn_args;
  CLI::App* learn = app.add_subcommand(
      "learn", "learn a policy as an experiment file says; one line and one CSV row per iteration");
  learn->add_option("experiment", learn_args.experiment, "experiment file (TOML)")->required();
  learn->add_option("--backend", learn_args.backend, "overrides [experiment] backend");
  learn->add_option(
      "--learner", learn_args.learner,
      "overrides [experiment] learner: fd, reinforce, pi2, pibb, cem, cmaes (or a plugin's)");
  learn->add_option("--seed", learn_args.seed, "overrides [experiment] seed")->check(kSeedCheck);
  learn->add_option("--set", learn_args.sets,
                    "table.key=value, as if the file said it (repeatable): e.g. "
                    "learner.reinforce.max_step=0, policy.variance=0.01, task.horizon=200");
  learn
      ->add_option("--jobs", learn_args.jobs,
                   "threads for a batch's rollouts (results do not depend on it)")
      ->check(CLI::Range(1, 256));
  learn->add_option("--out", learn_args.out, "directory for learn.csv")->capture_default_str();
  learn->add_flag("--check", learn_args.check,
                  "check the experiment file and the options, print ok; runs and writes nothing");

  SuiteArgs suite_args;
  CLI::App* suite = app.add_subcommand(
      "suite",
      "every run a suite file asks for, then CSV exports, figures and report.md; started by "
      "mpirun or srun with N processes, rank 0 coordinates and writes, the others run units "
      "(README \"MPI\")");
  suite->add_option("suite_file", suite_args.file, "suite file (TOML)")->required();
  suite->add_option("--out", suite_args.out, "results directory")->capture_default_str();
  suite
      ->add_option("--jobs", suite_args.jobs,
                   "runs in parallel (default: one per core; under MPI: on each worker, "
                   "default 1)")
      ->check(CLI::Range(1, 256));
  suite->add_flag("--check", suite_args.check,
                  "check the suite file and every experiment file it names, print ok; runs and "
                  "writes nothing");
  suite->add_flag("--plan", suite_args.plan,
                  "print the runs that need no other run's result as CSV (key, kind, unit_id, "
                  "expected_cost in physics steps) and how many depend on them; runs and writes "
                  "nothing");
  suite->add_flag("--resume", suite_args.resume,
                  "keep the finished runs in --out and do only the others");
  suite->add_option("--plots", suite_args.plot_script,
                    "figure script (default: plots/plot_suite.py beside the suite file, else "
                    "experiments/plots/plot_suite.py of the source tree)");
  suite->add_option("--python", suite_args.python, "Python with matplotlib for the figures")
      ->capture_default_str();
  std::string shard_text;
  suite
      ->add_option("--shard", shard_text,
                   "K/N: run only the K-th of N shares of the independent runs into --out; "
                   "`peglab merge` combines the shards and finishes the suite")
      ->check(kShardCheck);

  MergeArgs merge_args;
  CLI::App* merge = app.add_subcommand(
      "merge",
      "combine suite shards (suite --shard K/N) into one store, then finish the suite "
      "there: the dependent runs, CSV exports, figures, report");
  merge->add_option("out", merge_args.out, "results folder of the whole suite")->required();
  merge->add_option("shards", merge_args.shards, "the shards' --out folders")->required();
  merge->add_option("--suite", merge_args.suite_file,
                    "the suite file (default: the path the shards recorded)");
  merge->add_option("--jobs", merge_args.jobs, "runs in parallel (default: one per core)")
      ->check(CLI::Range(1, 256));
  merge->add_option("--plots", merge_args.plot_script, "figure script (as for suite)");
  merge->add_option("--python", merge_args.python, "Python with matplotlib for the figures")
      ->capture_default_str();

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

  // started by mpirun/srun with more than one process: only a suite is shared out; rank 0
  // speaks for all (a worker's errors reach it as messages)
  const bool distributed = messenger != nullptr && messenger->size() > 1;
  const bool worker = distributed && messenger->rank() != 0;
  if (distributed && (!suite->parsed() || suite_args.check || suite_args.plan)) {
    if (suite->parsed()) return worker ? 0 : run_suite(catalog, suite_args);  // --check, --plan
    if (!worker) {
      fmt::print(stderr,
                 "peglab: error: started by an MPI launcher with {} processes: only `peglab "
                 "suite` runs over MPI; start `peglab {}` without mpirun/srun\n",
                 messenger->size(), app.get_subcommands().front()->get_name());
    }
    return 2;
  }
  if (distributed) {
    suite_args.messenger = messenger;
    suite_detail::arm_stop_workers();
  }

  try {
    // every plugin before any name is looked up: an entry's address is fixed from here on
    for (const std::string& path : plugin_paths) load_plugin(catalog, path, "--plugin");
    if (const char* env = std::getenv("PEGLAB_PLUGIN_PATH"); env != nullptr) {
      load_plugin_path(catalog, env);
    }
    if (learn->parsed()) load_experiment_plugins(catalog, learn_args.experiment, learn_args.sets);
    if (robust->parsed())
      load_experiment_plugins(catalog, robust_args.experiment, robust_args.sets);
    if (suite->parsed()) {
      try {
        load_suite_plugins(catalog, suite_args.file);
      } catch (const std::exception& e) {
        if (!worker) throw;
        // the worker tells the coordinator, which ends the run with the message
        suite_args.worker_failure = e.what();
        suite_args.worker_failure_is_input = dynamic_cast<const InputError*>(&e) != nullptr;
      }
    }
    if (!shard_text.empty()) {
      const auto slash = shard_text.find('/');
      suite_args.shard_index = std::stoi(shard_text.substr(0, slash));
      suite_args.shard_count = std::stoi(shard_text.substr(slash + 1));
    }
    if (list->parsed()) {
      print_list(catalog, with_params);
      return 0;
    }
    if (rollout->parsed()) return run_rollout(catalog, rollout_args);
    if (compare->parsed()) return run_compare(catalog, compare_args);
    if (render->parsed()) return run_render(catalog, render_args);
    if (refine->parsed()) return run_refine(catalog, refine_args);
    if (check_task->parsed()) return run_check_task(catalog, check_args);
    if (robust->parsed()) return run_robustness(catalog, robust_args);
    if (learn->parsed()) return run_learn(catalog, learn_args);
    if (suite->parsed()) return run_suite(catalog, suite_args);
    if (merge->parsed()) return run_merge(catalog, merge_args);
  } catch (const InputError& e) {
    if (distributed) suite_detail::stop_workers(*messenger);
    fmt::print(stderr, "peglab: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    if (distributed) suite_detail::stop_workers(*messenger);
    fmt::print(stderr, "peglab: failed: {}\n", e.what());
    return 1;
  }
  return 2;
}

}  // namespace peglab
