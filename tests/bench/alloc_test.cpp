// No heap allocation inside a rollout's per-step loop, on every built backend.
//
// This binary replaces the global operator new/delete (C++ allocations: peglab, Bullet's
// and Box2D's C++ objects) and the malloc family (what the engines' own allocators call:
// b2Alloc, btAlignedAlloc, mju_malloc, and what operator new would call) with versions
// that count calls while counting is on and otherwise forward to glibc (__libc_malloc
// etc., glibc's documented way of replacing malloc). A CountingWorld wraps the backend's
// World and pauses the count during reset(): what is counted is everything
// RolloutRunner::run does after the reset, i.e. the policy's begin_episode and the
// per-step loop (act, apply_wrench, step, pose, velocity, contact_summary, the
// trajectory's buffers), after a warm-up run of the same shape.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
#include <malloc.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "peglab/backends/builtin.hpp"
#include "peglab/core/backend.hpp"
#include "peglab/core/registry.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/policies/dmp.hpp"
#include "peglab/tasks/peg_insertion.hpp"

// ---- counting allocator ------------------------------------------------------------------------

extern "C" {
void* __libc_malloc(std::size_t size);
void __libc_free(void* p);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
}

namespace {

std::atomic<bool> g_counting{false};
std::atomic<bool> g_in_step{false};  // inside World::step (the engine's own step)
// [inside World::step?][operator new (all forms), malloc family (malloc, calloc, realloc,
// the aligned forms)]
std::atomic<long> g_calls[2][2];
enum Kind { kNew = 0, kMalloc = 1 };

}  // namespace

/// Called on every counted allocation: to see where one comes from, run the failing case
/// under gdb with `break peglab_counted_allocation` and `bt` (and doctest's --no-breaks).
extern "C" [[gnu::noinline]] void peglab_counted_allocation() { asm volatile(""); }

namespace {

void note(Kind kind) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_calls[g_in_step.load(std::memory_order_relaxed) ? 1 : 0][kind].fetch_add(
        1, std::memory_order_relaxed);
    peglab_counted_allocation();
  }
}

void* new_block(std::size_t size) {
  note(kNew);
  if (void* p = __libc_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* new_aligned_block(std::size_t size, std::align_val_t alignment) {
  note(kNew);
  if (void* p = __libc_memalign(static_cast<std::size_t>(alignment), size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}

}  // namespace

extern "C" {
void* malloc(std::size_t size) noexcept {
  note(kMalloc);
  return __libc_malloc(size);
}
void free(void* p) noexcept { __libc_free(p); }
void* calloc(std::size_t count, std::size_t size) noexcept {
  note(kMalloc);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  note(kMalloc);
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  note(kMalloc);
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  note(kMalloc);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  note(kMalloc);
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(std::size_t size) noexcept {
  note(kMalloc);
  return __libc_valloc(size);
}
void* pvalloc(std::size_t size) noexcept {
  note(kMalloc);
  return __libc_pvalloc(size);
}
}

void* operator new(std::size_t size) { return new_block(size); }
void* operator new[](std::size_t size) { return new_block(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  note(kNew);
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  note(kNew);
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return new_aligned_block(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return new_aligned_block(size, alignment);
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  note(kNew);
  return __libc_memalign(static_cast<std::size_t>(alignment), size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  note(kNew);
  return __libc_memalign(static_cast<std::size_t>(alignment), size == 0 ? 1 : size);
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  __libc_free(p);
}

namespace {

struct Counts {
  long step_new = 0, step_malloc = 0;    // inside World::step
  long other_new = 0, other_malloc = 0;  // anywhere else (peglab's loop, policy, adapter)
  long step() const { return step_new + step_malloc; }
  long other() const { return other_new + other_malloc; }
};

/// Counts the allocations made while it lives (except during a CountingWorld's reset).
class AllocationCount {
 public:
  AllocationCount() {
    for (auto& where : g_calls) {
      for (auto& c : where) c = 0;
    }
    g_counting = true;
  }
  ~AllocationCount() { g_counting = false; }
  AllocationCount(const AllocationCount&) = delete;
  AllocationCount& operator=(const AllocationCount&) = delete;

  Counts stop() {
    g_counting = false;
    return Counts{g_calls[1][kNew], g_calls[1][kMalloc], g_calls[0][kNew], g_calls[0][kMalloc]};
  }
};

/// Forwards to a backend's World; its reset() is not counted (Box2D and Bullet rebuild
/// their engine there by design: before the per-step loop, once per episode).
class CountingWorld final : public peglab::World {
 public:
  explicit CountingWorld(std::unique_ptr<peglab::World> inner) : inner_(std::move(inner)) {}

  peglab::BodyId add_body(const peglab::BodyDef& def) override { return inner_->add_body(def); }
  void set_gravity(peglab::Vec2 gravity) override { inner_->set_gravity(gravity); }
  void apply_wrench(peglab::BodyId body, const peglab::Wrench& wrench) override {
    inner_->apply_wrench(body, wrench);
  }
  void step(double dt) override {
    g_in_step = true;
    inner_->step(dt);
    g_in_step = false;
  }
  peglab::Pose pose(peglab::BodyId body) const override { return inner_->pose(body); }
  peglab::Twist velocity(peglab::BodyId body) const override { return inner_->velocity(body); }
  peglab::ContactSummary contact_summary() const override { return inner_->contact_summary(); }
  void contacts(std::vector<peglab::ContactPoint>& out) const override { inner_->contacts(out); }
  void reset() override {
    const bool was_counting = g_counting.exchange(false);
    inner_->reset();
    g_counting = was_counting;
  }
  const peglab::Capabilities& capabilities() const override { return inner_->capabilities(); }
  std::size_t body_count() const override { return inner_->body_count(); }

 private:
  std::unique_ptr<peglab::World> inner_;
};

const peglab::BackendEntry& backend(const std::string& name) {
  static const peglab::Registry<peglab::BackendEntry> registry = [] {
    peglab::Registry<peglab::BackendEntry> r{"backend"};
    peglab::register_builtin_backends(r);
    return r;
  }();
  return registry.at(name);
}

/// Runs policy once to warm up, then again counting.
Counts count_allocations(const std::string& name, peglab::Policy& policy) {
  const peglab::PegInsertionTask task{peglab::PegInsertionConfig{}};
  peglab::RolloutRunner runner(std::make_unique<CountingWorld>(backend(name).create()), task);
  peglab::Trajectory trajectory;
  peglab::RandomStream warm_up_rng(peglab::StreamKey{3, 0, 0, 0});
  runner.run(policy, warm_up_rng, trajectory);  // sizes every buffer, compiles MuJoCo's model

  peglab::RandomStream rng(peglab::StreamKey{3, 0, 1, 0});
  Counts counts;
  {
    AllocationCount count;
    runner.run(policy, rng, trajectory);
    counts = count.stop();
  }
  REQUIRE(trajectory.steps == task.episode().horizon);
  MESSAGE(name, ": per-step loop of one rollout: ", counts.step_new, " operator new and ",
          counts.step_malloc, " malloc-family calls inside World::step, ", counts.other_new,
          " and ", counts.other_malloc, " elsewhere");
  return counts;
}

/// The seed's PD controller (K = 1, D = 0.5): jams at the slot mouth.
peglab::PdPolicy pd_policy() { return peglab::PdPolicy(1.0, 0.5); }

/// The DMP with the documented forcing theta_y = 1.5 and parameter exploration (so the
/// policy writes records every step): inserts.
peglab::DmpPolicy exploring_dmp() {
  peglab::DmpConfig config;
  config.weights[static_cast<std::size_t>(peglab::Dof::y)] = {1.5};
  config.exploration = peglab::Exploration::parameter;
  return peglab::DmpPolicy(config);
}

/// Nothing allocates in the per-step loop, the engine's step included.
void check_whole_loop(const std::string& name) {
  SUBCASE("pd") {
    peglab::PdPolicy pd = pd_policy();
    const Counts c = count_allocations(name, pd);
    CHECK(c.other() == 0);
    CHECK(c.step() == 0);
  }
  SUBCASE("dmp") {
    peglab::DmpPolicy dmp = exploring_dmp();
    const Counts c = count_allocations(name, dmp);
    CHECK(c.other() == 0);
    CHECK(c.step() == 0);
  }
}

/// Nothing allocates in the per-step loop outside the engine's step: RolloutRunner, the
/// policy, and the adapter's pose, velocity, contact_summary and apply_wrench.
void check_outside_step(const std::string& name) {
  SUBCASE("pd") {
    peglab::PdPolicy pd = pd_policy();
    CHECK(count_allocations(name, pd).other() == 0);
  }
  SUBCASE("dmp") {
    peglab::DmpPolicy dmp = exploring_dmp();
    CHECK(count_allocations(name, dmp).other() == 0);
  }
}

}  // namespace

TEST_CASE("the counting allocator sees allocations") {
  Counts c;
  {
    AllocationCount count;
    int* volatile p = new int(1);  // volatile: the pairs must not be optimised away
    void* volatile q = std::malloc(16);
    std::free(q);
    delete p;
    c = count.stop();
  }
  CHECK(c.other_new == 1);
  CHECK(c.other_malloc == 1);
  CHECK(c.step() == 0);
}

// KNOWN GAP (docs/benchmarks.md, "Allocations"): Box2D and Bullet allocate inside their step in
// every episode, because the adapters' reset() rebuilds the engine (a new b2World, whose
// block allocator gets its contact chunk at the first contact; a new Bullet dispatcher,
// broadphase, solver and world, whose arrays grow again). Those two cases are expected to
// fail (doctest::should_fail) until the adapters reset in place; they then report
// "should have failed": remove the decorator. Everything outside the engine's step is
// held strictly on every backend.
#if PEGLAB_HAVE_BOX2D
TEST_CASE("no allocation in the rollout's per-step loop outside the engine's step: box2d") {
  check_outside_step("box2d");
}
TEST_CASE("no allocation in the rollout's per-step loop: box2d" * doctest::should_fail()) {
  check_whole_loop("box2d");
}
#endif
#if PEGLAB_HAVE_BULLET
TEST_CASE("no allocation in the rollout's per-step loop outside the engine's step: bullet") {
  check_outside_step("bullet");
}
TEST_CASE("no allocation in the rollout's per-step loop: bullet" * doctest::should_fail()) {
  check_whole_loop("bullet");
}
#endif
#if PEGLAB_HAVE_MUJOCO
TEST_CASE("no allocation in the rollout's per-step loop outside the engine's step: mujoco") {
  check_outside_step("mujoco");
}
TEST_CASE("no allocation in the rollout's per-step loop: mujoco") { check_whole_loop("mujoco"); }
#endif
#if PEGLAB_HAVE_ODE
TEST_CASE("no allocation in the rollout's per-step loop outside the engine's step: ode") {
  check_outside_step("ode");
}
TEST_CASE("no allocation in the rollout's per-step loop: ode") { check_whole_loop("ode"); }
#endif
#if PEGLAB_HAVE_DART
TEST_CASE("no allocation in the rollout's per-step loop outside the engine's step: dart") {
  check_outside_step("dart");
}
// DART allocates inside World::step by design (measured: 26 malloc calls a step without
// contact, Eigen's dynamic matrices; with contacts a ContactConstraint per contact point and
// the LCP's arrays, about 160 a step in the PD jam): expected to fail, outside the step it holds
TEST_CASE("no allocation in the rollout's per-step loop: dart" * doctest::should_fail()) {
  check_whole_loop("dart");
}
#endif
