// The raw engine loops that peglab-bench times (backends/<engine>/bench/) simulate exactly
// what a peglab rollout of the peg task with the PD controller does: the same final state,
// bit for bit, on every backend (the raw loops use the adapters' settings and the same
// arithmetic for the wrench). If this fails, peglab-bench's overhead_ratio compares two
// different simulations.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <array>
#include <memory>
#include <string>

#include "peglab/backends/builtin.hpp"
#include "peglab/core/backend.hpp"
#include "peglab/core/registry.hpp"
#include "peglab/core/rollout.hpp"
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

peglab::Trajectory peglab_rollout(const std::string& backend, peglab::Policy& policy) {
  peglab::Registry<peglab::BackendEntry> registry{"backend"};
  peglab::register_builtin_backends(registry);
  const peglab::PegInsertionTask task{peglab::PegInsertionConfig{}};
  peglab::RolloutRunner runner(registry.at(backend).create(), task);
  peglab::RandomStream rng(peglab::StreamKey{1, 0, 0, 0});
  peglab::Trajectory trajectory;
  runner.run(policy, rng, trajectory);
  runner.run(policy, rng, trajectory);  // after a reset, as in the benchmark
  return trajectory;
}

template <class Raw>
void check_same_final_state(const std::string& backend) {
  Raw raw;
  double raw_final[6];
  raw.run(2, raw_final);

  peglab::PdPolicy pd(1.0, 0.5);
  peglab::DmpPolicy dmp_at_zero{peglab::DmpConfig{}};  // all weights 0: the PD controller
  const std::array<peglab::Policy*, 2> policies{&pd, &dmp_at_zero};
  for (peglab::Policy* policy : policies) {
    const peglab::Trajectory t = peglab_rollout(backend, *policy);
    REQUIRE(t.steps == 300);
    REQUIRE_FALSE(t.diverged);
    const peglab::State& s = t.final_state();
    INFO(backend, ": peglab final state (", s[0], ", ", s[1], ", ", s[2], ", ", s[3], ", ", s[4],
         ", ", s[5], "), raw (", raw_final[0], ", ", raw_final[1], ", ", raw_final[2], ", ",
         raw_final[3], ", ", raw_final[4], ", ", raw_final[5], ")");
    for (int i = 0; i < 6; ++i) CHECK(s[i] == raw_final[i]);
  }
  // and it is the documented jam at the slot mouth, not some other motion
  CHECK(raw_final[1] > -8.0);
}

}  // namespace

#if PEGLAB_HAVE_BOX2D
TEST_CASE("raw loop and peglab rollout end in the same state: box2d") {
  check_same_final_state<peglab::bench::RawPegBox2d>("box2d");
}
#endif
#if PEGLAB_HAVE_BULLET
TEST_CASE("raw loop and peglab rollout end in the same state: bullet") {
  check_same_final_state<peglab::bench::RawPegBullet>("bullet");
}
#endif
#if PEGLAB_HAVE_MUJOCO
TEST_CASE("raw loop and peglab rollout end in the same state: mujoco") {
  check_same_final_state<peglab::bench::RawPegMujoco>("mujoco");
}
#endif
#if PEGLAB_HAVE_ODE
TEST_CASE("raw loop and peglab rollout end in the same state: ode") {
  check_same_final_state<peglab::bench::RawPegOde>("ode");
}
#endif
#if PEGLAB_HAVE_DART
TEST_CASE("raw loop and peglab rollout end in the same state: dart") {
  check_same_final_state<peglab::bench::RawPegDart>("dart");
}
#endif
