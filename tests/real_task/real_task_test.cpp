// The learners on the real task: the seed's peg insertion on Box2D, with fixed seeds.
//
// Every run here is loaded from the experiment files themselves
// (experiments/seed_dmp.toml, experiments/seed_linear.toml) by load_learning_problem and
// run by run_learning, the loop behind `peglab learn`, so each test is exactly
//
//   peglab learn experiments/seed_<dmp|linear>.toml --backend box2d --learner L --seed S
//
// and cannot drift from the files (their comments say why each setting differs from the
// seed's Tables 1-2). The numbers in the comments were measured with that command
// (Debian 12, Box2D 2.4.1, Release) at the default physics step (32 substeps); the seeds
// 1-10 statistics are the full suite's Box2D rows (experiments/seed_reproduction.toml). The DMP
// problem's success region is a narrow valley in (theta_y, theta_theta) (docs/task.md
// "Calibration"), so a gradient learner's run is sensitive to everything that moves its path; the
// budgets leave some room, and the comments give the many-seed statistics the fixed seeds were
// taken from.
//
// A diverged noise-free rollout has an infinite recorded cost, so "the cost went down"
// cannot be satisfied by a rollout that blew up.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cstdint>
#include <string>

#include "peglab/builtin/catalog.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/experiments/learning.hpp"

namespace peglab {
namespace {

const Catalog& catalog() {
  static const Catalog c = builtin_catalog();  // the problems point into it
  return c;
}

LearningProblem problem_from(const std::string& experiment, const std::string& learner,
                             std::uint64_t seed) {
  const ExperimentFile file =
      ExperimentFile::load(std::string(PEGLAB_EXPERIMENTS_DIR) + "/" + experiment);
  LearningOverrides overrides;
  overrides.backend = "box2d";
  overrides.learner = learner;
  overrides.seed = seed;
  return load_learning_problem(catalog(), file, overrides);
}

double initial_cost(const LearningResult& r) { return r.records.front().noise_free_cost; }
double final_cost(const LearningResult& r) { return r.records.back().noise_free_cost; }

}  // namespace

// The start, theta = 0, is the PD controller, which jams (noise-free cost 141681, README
// "Calibration"); every DMP run below starts there.

TEST_CASE("real_task_pi2_learns_the_seed_dmp_problem") {
  // Measured, seeds 1-10: learned on 9/10 within 400 iterations, in 630-1440 rollouts,
  // median 975, quartiles 870-1150 (seed 3 not). Seed 1: 174 iterations, 870 rollouts,
  // cost 141681 -> 47620.
  const LearningResult run = run_learning(problem_from("seed_dmp.toml", "pi2", 1), {});
  CHECK(initial_cost(run) > 1e5);
  CHECK(run.learned);
  CHECK(run.rollouts <= 1000);
  CHECK(final_cost(run) < 0.5 * initial_cost(run));
}

TEST_CASE("real_task_pi2_path_cost_uses_the_r_of_the_cost_table") {
  // One R: [cost] control_cost is both the rollouts' control cost and PI^2's R in S (it
  // used to take a second R from [learner.pi2], so changing [cost] left S unchanged)
  const auto first_update = [](const std::string& control_cost) {
    ExperimentFile file =
        ExperimentFile::load(std::string(PEGLAB_EXPERIMENTS_DIR) + "/seed_dmp.toml");
    file.set("cost.control_cost=" + control_cost);
    file.set("experiment.max_iterations=1");
    LearningOverrides overrides;
    overrides.backend = "box2d";
    overrides.learner = "pi2";
    overrides.seed = 1;
    const LearningProblem problem = load_learning_problem(catalog(), file, overrides);
    CHECK(problem.policy->control_cost() == std::stod(control_cost));
    const LearningResult run = run_learning(problem, {});
    REQUIRE(run.records.size() == 2u);
    return Eigen::VectorXd(run.records[1].theta - run.records[0].theta);
  };
  const Eigen::VectorXd r1 = first_update("1"), r1000 = first_update("1000");
  CHECK(r1.norm() > 0.0);
  CHECK((r1 - r1000).norm() > 1e-3 * r1.norm());
}

TEST_CASE("real_task_gaussian_search_lowers_the_cost_of_the_seed_dmp_problem") {
  // PI^BB and CEM with their defaults (K = 10, Sigma_0 = 0.01 I, covariance adaptation at
  // 0.3) from theta = 0. Measured, seed 1, 10 iterations: PI^BB 141681 -> 106183, CEM
  // learns at iteration 7 (70 rollouts, cost 52244, theta (0.18, -0.14), in the valley).
  // PI^BB goes down the cliff towards theta_y < 0 and stays on the jammed plateau.
  // CMA-ES (lambda = 6, sigma_0 = 0.3), 10 iterations, 60 rollouts: down the same cliff,
  // 141681 -> 112225; over 200 iterations seeds 1-10 end on the plateau (cost
  // 1.0339e5) but for seed 5, which learns at iteration 3.
  for (const std::string learner : {"pibb", "cem", "cmaes"}) {
    CAPTURE(learner);
    LearningProblem problem = problem_from("seed_dmp.toml", learner, 1);
    problem.max_iterations = 10;
    const LearningResult run = run_learning(problem, {});
    CHECK(run.rollouts <= 100);
    CHECK(final_cost(run) < 0.9 * initial_cost(run));
  }
}

TEST_CASE("real_task_pi2_learns_with_three_bases_per_dof") {
  // experiments/dmp_three_bases.toml: p = 3 per learned DOF, 6 parameters, PI2 with its
  // own [policy.pi2] variance 0.01. Measured, seeds 1-10: 10/10 in 170-375 rollouts,
  // median 208; seed 1: 48 iterations, 240 rollouts.
  const LearningProblem problem = problem_from("dmp_three_bases.toml", "pi2", 1);
  REQUIRE(problem.initial.size() == 6);
  CHECK(problem.learning_policy_params.real("variance") == 0.01);
  const LearningResult run = run_learning(problem, {});
  CHECK(run.learned);
  CHECK(run.rollouts <= 300);
  CHECK(final_cost(run) < 0.5 * initial_cost(run));
}

TEST_CASE("real_task_reinforce_learns_the_seed_dmp_problem") {
  // Measured with seed_dmp.toml's settings (max_step 0.02; the file's comment says why):
  // seeds 1-10 learned on 10/10 in 105-750 rollouts, median 385, quartiles 274-484
  // (seeds 1-60: 60/60, median 262). Seed 1: 54 iterations, 270 rollouts, cost 141681 -> 46833;
  // seed 2: 96 iterations, 480 rollouts, cost -> 34932. Without max_step, seeds 1-10 learn on 3
  // (the others are thrown far off, most where every rollout diverges: suite group
  // dmp_seed_updates).
  for (const std::uint64_t seed : {1u, 2u}) {
    CAPTURE(seed);
    const LearningResult run = run_learning(problem_from("seed_dmp.toml", "reinforce", seed), {});
    CHECK(run.learned);
    CHECK(run.rollouts <= 700);
    CHECK(final_cost(run) < 0.5 * initial_cost(run));
  }
}

TEST_CASE("real_task_fd_lowers_the_cost_of_the_seed_dmp_problem_and_learns") {
  // FD runs the DMP without noise and perturbs along the axes, so its run is the same for
  // every seed. Measured: the noise-free cost falls from 141681 to 141359 in 5 iterations
  // (20 rollouts), and the task is learned after 24 iterations (96 rollouts), cost 48489.
  LearningProblem early = problem_from("seed_dmp.toml", "fd", 1);
  early.max_iterations = 5;
  const LearningResult first = run_learning(early, {});
  CHECK_FALSE(first.learned);
  CHECK(final_cost(first) < initial_cost(first));
  const LearningResult run = run_learning(problem_from("seed_dmp.toml", "fd", 1), {});
  CHECK(run.learned);
  CHECK(run.rollouts <= 100);
  CHECK(final_cost(run) < 0.5 * initial_cost(run));
}

TEST_CASE("real_task_without_the_stop_rule_the_run_goes_on_and_notes_its_first_success") {
  // stop_when_learned = false: FD (the same run for every seed) first succeeds at
  // iteration 24 after 96 rollouts, as above, then runs on to max_iterations
  LearningProblem problem = problem_from("seed_dmp.toml", "fd", 1);
  problem.stop_when_learned = false;
  problem.max_iterations = 28;
  const LearningResult run = run_learning(problem, {});
  CHECK(run.learned);
  REQUIRE(run.records.size() == 29u);  // iterations 0-28
  REQUIRE(run.first_success() != nullptr);
  CHECK(run.first_success()->iteration == 24);
  CHECK(run.first_success()->rollouts == 96);
  CHECK(run.rollouts == 112);
  CHECK(run.first_success() == &run.records[24]);
  CHECK(run.records[24].success);
  CHECK_FALSE(run.records[23].success);
}

TEST_CASE("real_task_reinforce_lowers_the_cost_of_the_linear_policy_and_learns") {
  // Measured, seeds 1-10: learned on 10/10 in 5-50 rollouts, median 30, quartiles 18-35.
  // Seed 1: 6 iterations, 30 rollouts, cost 13853 -> 10334.
  LearningProblem problem = problem_from("seed_linear.toml", "reinforce", 1);
  problem.max_iterations = 20;
  const LearningResult run = run_learning(problem, {});
  CHECK(final_cost(run) < 0.8 * initial_cost(run));
  CHECK(run.learned);
  CHECK(run.rollouts <= 50);
}

TEST_CASE("real_task_fd_lowers_the_cost_of_the_linear_policy") {
  // Measured (the same for every seed): 36 rollouts per iteration (18 parameters); the
  // noise-free cost falls from 13853 to 12586, 11605, 11195, 11035, 10930 in 5
  // iterations (180 rollouts), then stays near 10800 without learning (40 iterations).
  LearningProblem problem = problem_from("seed_linear.toml", "fd", 1);
  problem.max_iterations = 5;
  const LearningResult run = run_learning(problem, {});
  CHECK_FALSE(run.learned);
  CHECK(final_cost(run) < 0.85 * initial_cost(run));
}

TEST_CASE("real_task_one_and_two_threads_give_identical_records") {
  // Each rollout's random stream is keyed by (seed, run, iteration, k), never by thread.
  for (const std::string learner : {"pi2", "reinforce"}) {
    CAPTURE(learner);
    LearningProblem problem = problem_from("seed_dmp.toml", learner, 3);
    problem.max_iterations = 8;
    problem.jobs = 1;
    const LearningResult one = run_learning(problem, {});
    problem.jobs = 2;
    const LearningResult two = run_learning(problem, {});
    REQUIRE(one.records.size() == two.records.size());
    for (std::size_t i = 0; i < one.records.size(); ++i) {
      CAPTURE(i);
      CHECK(one.records[i].theta == two.records[i].theta);
      CHECK(one.records[i].noise_free_cost == two.records[i].noise_free_cost);
      // NaN at iteration 0 (no batch), so compare the bits' meaning, not ==
      const double a = one.records[i].batch_mean_cost, b = two.records[i].batch_mean_cost;
      CHECK((a == b || (a != a && b != b)));
    }
    // and the run moved theta, so the comparison is not of two unchanged vectors
    CHECK(one.records.back().theta != one.records.front().theta);
  }
}

}  // namespace peglab
