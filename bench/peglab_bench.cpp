// peglab-bench: what a peglab rollout costs beside the engine's own loop, how batches
// scale with threads, what a reset and a learner update cost. See docs/benchmarks.md.
//
// For each built backend:
//   overhead/<backend>  one raw engine episode (backends/<engine>/bench/, no peglab type) and
//                       one peglab episode (RolloutRunner + PdPolicy) of the same peg scene,
//                       alternated within the loop and timed separately with a steady
//                       clock; counters raw_us_per_step, peglab_us_per_step (per physics
//                       step), overhead_ratio = peglab / raw time (sums), and
//                       overhead_ratio_median (median of the per-iteration ratios). The
//                       setup checks that both end in the same state (final_state_max_diff).
//   parallel/<backend>  batches of kBatch rollouts on 1 and on 2 threads (oneTBB, one
//                       RolloutRunner per thread), alternated; rollouts_per_s_1thread,
//                       rollouts_per_s_2threads, parallel_speedup (sums),
//                       parallel_speedup_median (of the per-iteration pairs), and
//                       cores_used_1thread, cores_used_2threads (process CPU time / wall
//                       time: below 1 and 2 when other processes took CPU time).
//   reset/<backend>     World::reset() right after an episode (manual time), and
//                       reset_fresh_us, a reset of a world that was just reset.
//   step_cost/<backend> peglab episodes at the default physics step (32 substeps) and at
//                       the seed-like one (4), alternated: ms_per_rollout_default,
//                       ms_per_rollout_seed_step and cost_ratio = default / seed-like.
// And, engine-free: learner_tell/<fd|reinforce|pi2>, one tell() on a synthetic batch of
// the seed's shape (2 parameters, 300 steps; 5 rollouts, FD's own 4 = 2 x 2 perturbations).
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "peglab/backends/builtin.hpp"
#include "peglab/core/backend.hpp"
#include "peglab/core/registry.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/learners/finite_differences.hpp"
#include "peglab/learners/pi2.hpp"
#include "peglab/learners/reinforce.hpp"
#include "peglab/policies/dmp.hpp"
#include "peglab/tasks/peg_insertion.hpp"
#if PEGLAB_HAVE_BOX2D
#include "peglab/bench/raw_box2d.hpp"
#endif
#if PEGLAB_HAVE_BULLET
#include "peglab/bench/raw_bullet.hpp"
#endif
#if PEGLAB_HAVE_MUJOCO
#include "peglab/bench/raw_mujoco.hpp"
#endif
#if PEGLAB_HAVE_ODE
#include "peglab/bench/raw_ode.hpp"
#endif
#if PEGLAB_HAVE_DART
#include "peglab/bench/raw_dart.hpp"
#endif

namespace {

using Clock = std::chrono::steady_clock;
using peglab::State;

double seconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

/// CPU time of the whole process (all threads) [s].
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

const peglab::Registry<peglab::BackendEntry>& backends() {
  static const peglab::Registry<peglab::BackendEntry> registry = [] {
    peglab::Registry<peglab::BackendEntry> r{"backend"};
    peglab::register_builtin_backends(r);
    return r;
  }();
  return registry;
}

/// The peg-insertion task at its defaults, shared (read-only) by every runner.
const peglab::PegInsertionTask& peg_task() {
  static const peglab::PegInsertionTask task{peglab::PegInsertionConfig{}};
  return task;
}

/// Physics steps per episode (300 control steps x the default 32 substeps).
int physics_steps_per_episode() {
  const peglab::EpisodeSpec& e = peg_task().episode();
  return e.horizon * e.substeps;
}

/// One peglab rollout of the peg scene under the seed's PD controller (K = 1, D = 0.5).
struct PeglabRollout {
  /// substeps 0: the task's own (32)
  explicit PeglabRollout(const char* backend, int substeps = 0)
      : runner(backends().at(backend).create(), peg_task(), substeps), policy(1.0, 0.5) {}

  void run() {
    peglab::RandomStream rng(peglab::StreamKey{1, 0, 0, 0});
    runner.run(policy, rng, trajectory);
  }

  peglab::RolloutRunner runner;
  peglab::PdPolicy policy;
  peglab::Trajectory trajectory;
};

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

// ---- raw engine loop vs peglab rollout, interleaved ----------------------------------------

template <class Raw>
void overhead(benchmark::State& state, const char* backend) {
  Raw raw;
  PeglabRollout peglab_side(backend);

  // warm-up (first contacts, MuJoCo's model compilation) and the equivalence check
  double raw_final[6];
  raw.run(1, raw_final);
  peglab_side.run();
  const State& end_state = peglab_side.trajectory.final_state();
  double max_diff = 0.0;
  for (int i = 0; i < 6; ++i) max_diff = std::max(max_diff, std::abs(raw_final[i] - end_state[i]));
  if (peglab_side.trajectory.steps != peg_task().episode().horizon || !(max_diff == 0.0)) {
    std::fprintf(stderr,
                 "peglab-bench: %s: raw and peglab final states differ by %.3g (peglab ran %d "
                 "steps)\n",
                 backend, max_diff, peglab_side.trajectory.steps);
  }

  double raw_s = 0.0, peglab_s = 0.0;
  std::vector<double> ratios;
  ratios.reserve(4096);
  std::int64_t episodes = 0;
  for (auto _ : state) {
    // alternate which side goes first, so that neither always follows the other
    double r = 0.0, p = 0.0;
    if (episodes % 2 == 0) {
      const auto t0 = Clock::now();
      raw.run(1);
      const auto t1 = Clock::now();
      peglab_side.run();
      const auto t2 = Clock::now();
      r = seconds(t0, t1);
      p = seconds(t1, t2);
    } else {
      const auto t0 = Clock::now();
      peglab_side.run();
      const auto t1 = Clock::now();
      raw.run(1);
      const auto t2 = Clock::now();
      p = seconds(t0, t1);
      r = seconds(t1, t2);
    }
    raw_s += r;
    peglab_s += p;
    ratios.push_back(p / r);
    ++episodes;
    benchmark::DoNotOptimize(peglab_side.trajectory.states.data());
  }
  const double steps = static_cast<double>(episodes) * physics_steps_per_episode();
  state.counters["raw_us_per_step"] = 1e6 * raw_s / steps;
  state.counters["peglab_us_per_step"] = 1e6 * peglab_s / steps;
  state.counters["overhead_ratio"] = peglab_s / raw_s;
  state.counters["overhead_ratio_median"] = median(ratios);
  state.counters["final_state_max_diff"] = max_diff;
}

// ---- batches on 1 and 2 threads ---------------------------------------------------------------

constexpr int kBatch = 24;

void parallel(benchmark::State& state, const char* backend) {
  // one runner per thread slot of the arena; slot 0 serves the 1-thread arena too
  std::vector<std::unique_ptr<PeglabRollout>> workers;
  for (int i = 0; i < 2; ++i) workers.push_back(std::make_unique<PeglabRollout>(backend));
  tbb::task_arena one(1), two(2);
  auto batch = [&workers](tbb::task_arena& arena) {
    arena.execute([&workers] {
      tbb::parallel_for(
          tbb::blocked_range<int>(0, kBatch, 1),
          [&workers](const tbb::blocked_range<int>& range) {
            const int slot = tbb::this_task_arena::current_thread_index();
            PeglabRollout& w = *workers[static_cast<std::size_t>(slot)];
            for (int k = range.begin(); k != range.end(); ++k) {
              peglab::RandomStream rng(peglab::StreamKey{1, 0, 0, static_cast<std::uint64_t>(k)});
              w.runner.run(w.policy, rng, w.trajectory);
            }
          },
          tbb::simple_partitioner());
    });
  };
  batch(one);  // warm-up: first contacts, model compilation, the arenas' threads
  batch(two);

  double one_s = 0.0, two_s = 0.0, one_cpu_s = 0.0, two_cpu_s = 0.0;
  std::vector<double> speedups;  // of each iteration's adjacent pair of batches
  speedups.reserve(1024);
  std::int64_t batches = 0;
  for (auto _ : state) {
    const bool one_first = batches % 2 == 0;
    double pair[2] = {0.0, 0.0};
    for (int pass = 0; pass < 2; ++pass) {
      const bool on_one = (pass == 0) == one_first;
      const double cpu0 = process_cpu_seconds();
      const auto t0 = Clock::now();
      batch(on_one ? one : two);
      const double wall = seconds(t0, Clock::now());
      pair[on_one ? 0 : 1] = wall;
      if (on_one) {
        one_s += wall;
        one_cpu_s += process_cpu_seconds() - cpu0;
      } else {
        two_s += wall;
        two_cpu_s += process_cpu_seconds() - cpu0;
      }
    }
    speedups.push_back(pair[0] / pair[1]);
    ++batches;
  }
  const double rollouts = static_cast<double>(batches) * kBatch;
  state.counters["rollouts_per_s_1thread"] = rollouts / one_s;
  state.counters["rollouts_per_s_2threads"] = rollouts / two_s;
  state.counters["parallel_speedup"] = one_s / two_s;
  state.counters["parallel_speedup_median"] = median(speedups);
  // cores this process actually got (process CPU time / wall time): 1 and 2 when nothing
  // else competes for the CPUs; parallel_speedup ~ cores_used_2threads / cores_used_1thread
  // when the rollouts on two threads cost as much CPU time as on one
  state.counters["cores_used_1thread"] = one_cpu_s / one_s;
  state.counters["cores_used_2threads"] = two_cpu_s / two_s;
}

// ---- reset --------------------------------------------------------------------------------------

void reset_cost(benchmark::State& state, const char* backend) {
  PeglabRollout peglab_side(backend);
  peglab_side.run();
  peglab::World& world = peglab_side.runner.world();
  constexpr int kFreshResets = 10;
  double fresh_s = 0.0;
  std::int64_t n = 0;
  for (auto _ : state) {
    peglab_side.run();  // not timed: the reset below follows a full episode
    const auto t0 = Clock::now();
    world.reset();
    const auto t1 = Clock::now();
    for (int i = 0; i < kFreshResets; ++i) world.reset();
    const auto t2 = Clock::now();
    state.SetIterationTime(seconds(t0, t1));
    fresh_s += seconds(t1, t2);
    ++n;
  }
  state.counters["reset_fresh_us"] = 1e6 * fresh_s / (static_cast<double>(n) * kFreshResets);
}

// ---- the default physics step against the seed-like one -----------------------------------------

constexpr int kSeedLikeSubsteps = 4;

void step_cost(benchmark::State& state, const char* backend) {
  PeglabRollout fine(backend);
  PeglabRollout coarse(backend, kSeedLikeSubsteps);
  fine.run();  // warm-up
  coarse.run();
  double fine_s = 0.0, coarse_s = 0.0;
  std::int64_t n = 0;
  for (auto _ : state) {
    const bool fine_first = n % 2 == 0;  // alternate which goes first
    for (int pass = 0; pass < 2; ++pass) {
      const bool on_fine = (pass == 0) == fine_first;
      const auto t0 = Clock::now();
      (on_fine ? fine : coarse).run();
      (on_fine ? fine_s : coarse_s) += seconds(t0, Clock::now());
    }
    ++n;
  }
  state.counters["ms_per_rollout_default"] = 1e3 * fine_s / static_cast<double>(n);
  state.counters["ms_per_rollout_seed_step"] = 1e3 * coarse_s / static_cast<double>(n);
  state.counters["cost_ratio"] = fine_s / coarse_s;
  state.counters["default_substeps"] = fine.runner.substeps();
}

// ---- learner updates ----------------------------------------------------------------------------

/// A synthetic batch of the seed's shape: `rollouts` samples of T = 300 steps and n = 2
/// parameters (theta_y, theta_theta), with every field a learner reads filled with
/// plausible numbers (costs of the size the seed's Q = 100 gives, noise of variance 1e-3,
/// the DMP's decaying basis and activations).
std::vector<peglab::RolloutSample> synthetic_batch(int rollouts) {
  constexpr int kSteps = 300, kParams = 2;
  const double start_distance[kParams] = {13.0, 1.5707963267948966};  // |s0 - g| for y, theta
  const double alpha = std::log(100.0) / 6.0, dt = 0.02;
  std::vector<peglab::RolloutSample> batch;
  peglab::RandomStream rng(peglab::StreamKey{7, 0, 0, 0});
  for (int k = 0; k < rollouts; ++k) {
    peglab::RolloutSample s;
    s.step_costs.resize(kSteps);
    s.noise.resize(kSteps, kParams);
    s.basis.resize(kSteps, kParams);
    s.activation.resize(kSteps, kParams);
    s.score.resize(kParams);
    for (int t = 0; t < kSteps; ++t) {
      const double z = std::exp(-alpha * t * dt);
      s.step_costs[t] = 100.0 * (14.0 * z + 0.1 * rng.uniform());
      for (int j = 0; j < kParams; ++j) {
        s.noise(t, j) = std::sqrt(1e-3) * rng.normal();
        s.basis(t, j) = z * start_distance[j];
        s.activation(t, j) = std::exp(-2.0 * (z - 0.95) * (z - 0.95));
      }
    }
    for (int j = 0; j < kParams; ++j) s.score[j] = 10.0 * rng.normal();
    s.cost = s.step_costs.sum();
    batch.push_back(std::move(s));
  }
  return batch;
}

std::unique_ptr<peglab::Learner> make_fd() {
  return std::make_unique<peglab::FiniteDifferences>(Eigen::VectorXd::Zero(2),
                                                     peglab::FiniteDifferencesConfig{});
}
std::unique_ptr<peglab::Learner> make_reinforce() {
  return std::make_unique<peglab::Reinforce>(Eigen::VectorXd::Zero(2), peglab::ReinforceConfig{});
}
std::unique_ptr<peglab::Learner> make_pi2() {
  peglab::Pi2Config config;
  config.groups = {1, 1};  // theta_y, theta_theta, each with its own basis
  return std::make_unique<peglab::Pi2>(Eigen::VectorXd::Zero(2), config);
}

void learner_tell(benchmark::State& state, std::unique_ptr<peglab::Learner> (*make)()) {
  std::unique_ptr<peglab::Learner> learner = make();
  const std::vector<peglab::RolloutSample> batch =
      synthetic_batch(static_cast<int>(learner->ask().size()));
  state.counters["rollouts"] = static_cast<double>(batch.size());
  for (auto _ : state) {
    peglab::UpdateInfo info = learner->tell(batch);
    benchmark::DoNotOptimize(info);
  }
  if (!learner->parameters().allFinite()) state.SkipWithError("theta is not finite");
}

void register_all() {
  using benchmark::RegisterBenchmark;
  auto add_backend = [](const char* name, auto overhead_fn) {
    RegisterBenchmark((std::string("overhead/") + name).c_str(), overhead_fn, name)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(4.0);
    RegisterBenchmark((std::string("parallel/") + name).c_str(), parallel, name)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(3.0);
    RegisterBenchmark((std::string("step_cost/") + name).c_str(), step_cost, name)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(3.0);
    RegisterBenchmark((std::string("reset/") + name).c_str(), reset_cost, name)
        ->Unit(benchmark::kMicrosecond)
        ->UseManualTime()
        ->Iterations(150);
  };
#if PEGLAB_HAVE_BOX2D
  add_backend("box2d", overhead<peglab::bench::RawPegBox2d>);
#endif
#if PEGLAB_HAVE_BULLET
  add_backend("bullet", overhead<peglab::bench::RawPegBullet>);
#endif
#if PEGLAB_HAVE_MUJOCO
  add_backend("mujoco", overhead<peglab::bench::RawPegMujoco>);
#endif
#if PEGLAB_HAVE_ODE
  add_backend("ode", overhead<peglab::bench::RawPegOde>);
#endif
#if PEGLAB_HAVE_DART
  add_backend("dart", overhead<peglab::bench::RawPegDart>);
#endif

  using Make = std::unique_ptr<peglab::Learner> (*)();
  const std::pair<const char*, Make> learners[] = {{"learner_tell/fd", make_fd},
                                                   {"learner_tell/reinforce", make_reinforce},
                                                   {"learner_tell/pi2", make_pi2}};
  for (const auto& [name, make] : learners) {
    RegisterBenchmark(name, learner_tell, make)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
