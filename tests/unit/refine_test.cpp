// The refinement analysis (experiments/refine.hpp) on synthetic ladders whose answers are
// known: a trajectory error C h^p gives observed order p, the converged step is where the
// deviation from the finest falls under the tolerance, and outcomes that flip are
// indeterminate. No physics here: the episodes are written down.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "peglab/core/errors.hpp"
#include "peglab/core/scene_recorder.hpp"
#include "peglab/experiments/refine.hpp"

namespace peglab {
namespace {

constexpr double kPeriod = 0.02;
constexpr int kSteps = 50;

// x(t) = 0.01 t + c h^p sin(t / 5) (+ offset), other pose coordinates 0; h = kPeriod / n.
Trajectory synthetic(int substeps, double c, double p, double offset = 0.0) {
  Trajectory tr;
  tr.steps = kSteps;
  tr.states.assign(kSteps + 1, State::Zero());
  tr.actions.assign(kSteps, Action::Zero());
  tr.contacts.assign(kSteps, ContactSummary{});
  const double h = kPeriod / substeps;
  for (int t = 0; t <= kSteps; ++t) {
    tr.states[static_cast<std::size_t>(t)][0] =
        0.01 * t + c * std::pow(h, p) * std::sin(t / 5.0) + offset;
  }
  return tr;
}

RefinementSettings ladder(std::vector<int> substeps, double tolerance) {
  RefinementSettings s;
  s.substeps = std::move(substeps);
  s.tolerance = tolerance;
  return s;
}

// An engine whose error is c h^p and whose outcome is success unless `fails(substeps,
// sample)` says otherwise.
EpisodeRunner engine_runner(double c, double p, std::function<bool(int, int)> fails = {}) {
  return [=](const std::string& backend, int substeps, double, int sample) {
    StudyEpisode e;
    e.trajectory = synthetic(substeps, c, p, backend == "shifted" ? 0.5 : 0.0);
    e.success = !(fails && fails(substeps, sample));
    return e;
  };
}

}  // namespace

TEST_CASE("refine_first_and_second_order_errors_give_their_observed_orders") {
  for (const double p : {1.0, 2.0}) {
    CAPTURE(p);
    const RefinementStudy st = run_refinement({"a"}, ladder({1, 2, 4, 8, 16, 32}, 1e-3),
                                              engine_runner(1.0, p), kPeriod, 0.0);
    const EngineLadder& e = st.engines.front();
    for (std::size_t k = 0; k + 2 < e.rungs.size(); ++k) {
      CHECK(e.rungs[k].order == doctest::Approx(p).epsilon(1e-9));
    }
    CHECK(std::isnan(e.rungs[e.rungs.size() - 2].order));  // needs two finer rungs
    CHECK(e.order == doctest::Approx(p).epsilon(1e-9));
    CHECK(e.rungs.back().deviation == 0.0);
  }
}

TEST_CASE("refine_converged_step_is_the_coarsest_under_the_tolerance_from_there_on") {
  // error h (c = 1, p = 1): deviation from the finest (h_f = 0.02/64) at n substeps is
  // (0.02/n - 0.02/64) * max|sin| over t = 0..50 (~1): under 2e-4 from n = 64/... -> 32
  const RefinementSettings s = ladder({4, 8, 16, 32, 64}, 4e-4);
  const RefinementStudy st = run_refinement({"a"}, s, engine_runner(1.0, 1.0), kPeriod, 0.0);
  const EngineLadder& e = st.engines.front();
  for (const Rung& r : e.rungs) {
    const double expected = (kPeriod / r.substeps - kPeriod / 64) * 1.0;  // sin(t/5) reaches 1
    CHECK(r.deviation == doctest::Approx(expected).epsilon(2e-3));
  }
  // deviations: 4.7e-3, 2.2e-3, 9.4e-4, 3.1e-4, 0 -> 32 is the first under 4e-4
  CHECK(e.verdict == "converged");
  CHECK(e.converged_substeps() == 32);
}

TEST_CASE("refine_outcome_changes_at_coarse_steps_only_move_the_converged_step") {
  // the outcome is wrong at 4 and 8 substeps (as a too coarse step inserting a peg that
  // jams when refined): the converged step is 16 even with a loose tolerance
  const RefinementStudy st =
      run_refinement({"a"}, ladder({4, 8, 16, 32, 64}, 1.0),
                     engine_runner(1.0, 1.0, [](int n, int) { return n <= 8; }), kPeriod, 0.0);
  const EngineLadder& e = st.engines.front();
  CHECK(e.rungs[0].outcome == Outcome::failure);
  CHECK(e.rungs[2].outcome == Outcome::success);
  CHECK(e.verdict == "converged");
  CHECK(e.converged_substeps() == 16);
}

TEST_CASE("refine_an_outcome_that_flips_at_the_finest_steps_is_indeterminate") {
  const RefinementStudy st =
      run_refinement({"a"}, ladder({4, 8, 16, 32}, 1.0),
                     engine_runner(1.0, 1.0, [](int n, int) { return n == 32; }), kPeriod, 0.0);
  CHECK(st.engines.front().verdict == "indeterminate");
  CHECK(st.engines.front().converged_index == -1);
}

TEST_CASE("refine_perturbed_outcomes_that_differ_at_the_finest_step_are_indeterminate") {
  RefinementSettings s = ladder({4, 8, 16, 32}, 1.0);
  s.perturbation = 1e-6;
  s.samples = 3;
  // sample 2 of each rung fails: a start perturbation changes the outcome
  const RefinementStudy st = run_refinement(
      {"a"}, s, engine_runner(1.0, 1.0, [](int, int k) { return k == 2; }), kPeriod, 0.0);
  const EngineLadder& e = st.engines.front();
  CHECK(e.verdict == "indeterminate");
  CHECK(e.rungs.back().perturbed == 3);
  CHECK(e.rungs.back().perturbed_successes == 2);
  CHECK(e.rungs.back().perturbed_outcome_changes == 1);
  // without the failing sample the same ladder converges
  const RefinementStudy calm = run_refinement({"a"}, s, engine_runner(1.0, 1.0), kPeriod, 0.0);
  CHECK(calm.engines.front().verdict == "converged");
  CHECK(calm.engines.front().rungs.back().perturbed_outcome_changes == 0);
}

TEST_CASE("refine_a_deviation_that_never_falls_under_the_tolerance_is_not_converged") {
  const RefinementStudy st =
      run_refinement({"a"}, ladder({1, 2, 4}, 1e-9), engine_runner(1.0, 1.0), kPeriod, 0.0);
  CHECK(st.engines.front().verdict == "not converged");
}

TEST_CASE("refine_reports_the_distance_between_engines_per_step") {
  const RefinementStudy st = run_refinement({"a", "shifted"}, ladder({2, 4, 8}, 1e-2),
                                            engine_runner(1.0, 1.0), kPeriod, 0.0);
  REQUIRE(st.pairs.size() == 1);
  for (std::size_t k = 0; k < st.cross_engine.size(); ++k) {
    CHECK(st.cross_engine[k] == doctest::Approx(0.5));  // the same errors, shifted by 0.5
    CHECK(st.outcomes_agree[k]);
  }
}

TEST_CASE("refine_refuses_a_ladder_that_does_not_increase") {
  CHECK_THROWS_AS(run_refinement({"a"}, ladder({4, 4}, 1.0), engine_runner(1, 1), kPeriod, 0),
                  InputError);
  CHECK_THROWS_AS(run_refinement({"a"}, ladder({8}, 1.0), engine_runner(1, 1), kPeriod, 0),
                  InputError);
}

TEST_CASE("trajectory_distance_is_infinite_for_a_diverged_run_and_impact_speed_reads_contacts") {
  Trajectory a = synthetic(4, 0.0, 1.0);
  Trajectory b = synthetic(4, 0.0, 1.0, 0.25);
  CHECK(trajectory_distance(a, b) == doctest::Approx(0.25));
  b.diverged = true;
  CHECK(trajectory_distance(a, b) == std::numeric_limits<double>::infinity());

  CHECK(impact_speed(a) == 0.0);  // no contacts
  a.states[10][3] = 3.0;          // vx 3, vy 4 at the start of step 10 ...
  a.states[10][4] = 4.0;
  a.contacts[10].count = 2;  // ... which ends touching
  a.states[20][3] = 9.0;     // faster, but no contact
  CHECK(impact_speed(a) == doctest::Approx(5.0));
}

TEST_CASE("perturbed_world_moves_only_dynamic_bodies_within_eps_and_by_key") {
  auto build = [](const StreamKey& key) {
    auto inner = std::make_unique<SceneRecorder>();
    SceneRecorder* seen = inner.get();
    std::unique_ptr<World> w = perturbed_world(std::move(inner), 1e-3, key);
    BodyDef wall;
    wall.type = BodyType::fixed;
    wall.pose = Pose{1.0, 2.0, 0.5};
    w->add_body(wall);
    BodyDef body;
    body.pose = Pose{-1.0, 4.0, 0.25};
    w->add_body(body);
    return std::make_pair(seen->bodies, std::move(w));
  };
  const auto [a, keep_a] = build(StreamKey{1, 2, 3, 4});
  const auto [b, keep_b] = build(StreamKey{1, 2, 3, 4});
  const auto [c, keep_c] = build(StreamKey{1, 2, 3, 5});
  CHECK(a[0].pose.x == 1.0);  // the fixed body is where it was defined
  CHECK(a[0].pose.theta == 0.5);
  const Pose& p = a[1].pose;
  CHECK(std::abs(p.x + 1.0) <= 1e-3);
  CHECK(std::abs(p.y - 4.0) <= 1e-3);
  CHECK(std::abs(p.theta - 0.25) <= 1e-3);
  CHECK((p.x != -1.0 || p.y != 4.0 || p.theta != 0.25));  // moved
  CHECK(b[1].pose.x == p.x);                              // same key, same offsets
  CHECK(b[1].pose.theta == p.theta);
  CHECK(c[1].pose.x != p.x);  // another key, other offsets
}

}  // namespace peglab
