// How an experiment file becomes a learning problem (experiments/src/learning.cpp):
// [policy], [policy.<learner>] over it, the exploration each learner needs, and the
// errors for tables and keys that cannot apply.
#include <doctest/doctest.h>

#include <string>

#include "input_error.hpp"
#include "peglab/builtin/catalog.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/experiments/learning.hpp"

namespace peglab {
namespace {

// The first backend this build has: the resolution does not depend on the engine, but it
// creates one world to fail early on bad settings.
std::string a_built_backend(const Catalog& catalog) {
  for (const BackendEntry& b : catalog.backends.entries()) {
    if (b.built) return b.name;
  }
  return "";
}

LearningOverrides learner(const std::string& name) {
  LearningOverrides o;
  o.learner = name;
  return o;
}

// What a learner would see of one rollout of the problem's policy at theta_0 (short
// horizon): which exploration records the policy made for the learner's needs
RolloutSample one_sample(const LearningProblem& problem) {
  ProblemRollouts rollouts(problem);
  return rollouts.run(problem.initial, StreamKey{1, 0, 1, 0}, false);
}

std::string dmp_file(const std::string& backend, const std::string& extra) {
  return "[experiment]\npolicy = \"dmp\"\nbackend = \"" + backend +
         "\"\n[task]\nhorizon = 5\nsubsteps = 2\n[policy]\nvariance = 0.001\ntheta_y = 0.5\n" +
         extra;
}

}  // namespace

TEST_CASE("learning_problem_policy_table_per_learner_overrides_the_shared_one") {
  const Catalog catalog = builtin_catalog();
  const std::string backend = a_built_backend(catalog);
  REQUIRE_FALSE(backend.empty());
  const ExperimentFile file = ExperimentFile::parse(
      dmp_file(backend, "[policy.reinforce]\nvariance = 1e-5\n"), "per_learner.toml");

  const LearningProblem pi2 = load_learning_problem(catalog, file, learner("pi2"));
  CHECK(pi2.learning_policy_params.real("variance") == 0.001);
  // PI^2 gets parameter-space records: the noise on theta at every step
  CHECK(one_sample(pi2).noise.rows() == 5);

  const LearningProblem reinforce = with_learner(pi2, file, "reinforce");
  CHECK(reinforce.learning_policy_params.real("variance") == 1e-5);
  // REINFORCE gets the score of action-space noise, and no parameter noise
  CHECK(one_sample(reinforce).score.size() == 2);
  CHECK(one_sample(reinforce).noise.size() == 0);
  // the shared keys still apply: the initial theta_y comes from [policy]
  REQUIRE(reinforce.initial.size() == 2);
  CHECK(reinforce.initial[0] == 0.5);

  // and back: with_learner starts from [policy], not from the previous learner's table
  CHECK(with_learner(reinforce, file, "pi2").learning_policy_params.real("variance") == 0.001);
  // FD runs the policy without noise: no score, no noise records
  const RolloutSample fd = one_sample(with_learner(reinforce, file, "fd"));
  CHECK(fd.score.size() == 0);
  CHECK(fd.noise.size() == 0);
}

TEST_CASE("learning_problem_linear_policy_per_learner_variance_and_fd_without_noise") {
  const Catalog catalog = builtin_catalog();
  const std::string backend = a_built_backend(catalog);
  REQUIRE_FALSE(backend.empty());
  const ExperimentFile file = ExperimentFile::parse(
      "[experiment]\npolicy = \"linear_gaussian\"\nbackend = \"" + backend +
          "\"\n[task]\nhorizon = 5\nsubsteps = 2\n[policy]\nvariance = 10.0\n[policy.reinforce]"
          "\nvariance = 2.5\n",
      "linear.toml");
  const LearningProblem reinforce = load_learning_problem(catalog, file, learner("reinforce"));
  CHECK(reinforce.learning_policy_params.real("variance") == 2.5);
  CHECK(one_sample(reinforce).score.size() == 18);
  // FD runs the policy without noise whatever the file says: the noise-free cost, no score
  const LearningProblem fd = with_learner(reinforce, file, "fd");
  const RolloutSample quiet = one_sample(fd);
  CHECK(quiet.score.size() == 0);
  ProblemRollouts rollouts(fd);
  CHECK(rollouts.run(fd.initial, StreamKey{7, 0, 1, 0}, false).cost == quiet.cost);
  // PI^2 needs parameter-space records, which the linear policy cannot give: refused at
  // load, naming the policy's line, rather than failing in the first update
  const std::string msg = test::input_error_of([&] { (void)with_learner(reinforce, file, "pi2"); });
  CHECK(msg.rfind("linear.toml:2: ", 0) == 0);
  CHECK(msg.find("parameter-space") != std::string::npos);
}

TEST_CASE("learning_problem_dmp_bases_from_basis_count_or_arrays") {
  const Catalog catalog = builtin_catalog();
  const std::string backend = a_built_backend(catalog);
  REQUIRE_FALSE(backend.empty());
  auto load = [&](const std::string& extra) {
    return load_learning_problem(catalog, ExperimentFile::parse(dmp_file(backend, extra), "b.toml"),
                                 learner("pi2"));
  };
  // basis_count spreads p bases: p parameters per learned DOF, one PI^2 group each
  const LearningProblem spread = load("basis_count = 3\n");
  CHECK(spread.initial.size() == 6);
  CHECK(spread.policy->groups() == std::vector<int>{3, 3});
  CHECK(spread.policy->parameter_names().front() == "theta_y_0");
  CHECK(spread.initial[0] == 0.5);  // every basis of y starts at [policy] theta_y
  CHECK(spread.initial[2] == 0.5);
  // arrays replace them; a learner's table wins over [policy]
  const LearningProblem arrays =
      load("centres = [0.9, 0.5]\nwidths = [3, 4]\n[policy.pi2]\ncentres = [0.8, 0.4]\n");
  CHECK(arrays.learning_policy_params.reals("centres") == std::vector<double>{0.8, 0.4});
  CHECK(arrays.learning_policy_params.reals("widths") == std::vector<double>{3.0, 4.0});
  CHECK(arrays.initial.size() == 4);
  CHECK(arrays.policy->groups() == std::vector<int>{2, 2});

  auto error = [&](const std::string& extra) {
    return test::input_error_of([&] { (void)load(extra); });
  };
  std::string msg = error("centres = [0.9, 0.5]\n");
  CHECK(msg.rfind("b.toml:10: ", 0) == 0);
  CHECK(msg.find("go together") != std::string::npos);
  msg = error("centres = [0.9, 0.5]\nwidths = [1]\n");
  CHECK(msg.rfind("b.toml:11: ", 0) == 0);
  msg = error("basis_count = 3\ncentres = [0.9, 0.5]\nwidths = [1, 1]\n");
  CHECK(msg.rfind("b.toml:10: ", 0) == 0);
  CHECK(msg.find("basis_count") != std::string::npos);
  CHECK(error("centres = [1.5]\nwidths = [1]\n").rfind("b.toml:10: ", 0) == 0);
  CHECK(error("centres = [0.5]\nwidths = [0]\n").rfind("b.toml:11: ", 0) == 0);
  CHECK(error("centres = \"many\"\nwidths = [1]\n").rfind("b.toml:10: ", 0) == 0);
}

TEST_CASE("learning_problem_stop_rule_is_a_named_key") {
  const Catalog catalog = builtin_catalog();
  const std::string backend = a_built_backend(catalog);
  REQUIRE_FALSE(backend.empty());
  const std::string head = "[experiment]\nbackend = \"" + backend + "\"\n";
  CHECK(load_learning_problem(catalog, ExperimentFile::parse(head, "a.toml")).stop_when_learned);
  CHECK_FALSE(load_learning_problem(
                  catalog, ExperimentFile::parse(head + "stop_when_learned = false\n", "b.toml"))
                  .stop_when_learned);
  const std::string msg = test::input_error_of([&] {
    (void)load_learning_problem(catalog,
                                ExperimentFile::parse(head + "stop_when_learned = 1\n", "c.toml"));
  });
  CHECK(msg.rfind("c.toml:3: ", 0) == 0);
  CHECK(msg.find("true or false") != std::string::npos);
}

TEST_CASE("learning_problem_bad_policy_tables_name_file_line_and_key") {
  const Catalog catalog = builtin_catalog();
  const std::string backend = a_built_backend(catalog);
  REQUIRE_FALSE(backend.empty());
  auto load = [&](const std::string& text) {
    const ExperimentFile file = ExperimentFile::parse(text, "bad.toml");
    (void)load_learning_problem(catalog, file, learner("pi2"));
  };
  // a table for a learner that does not exist
  std::string msg =
      test::input_error_of([&] { load(dmp_file(backend, "[policy.reinforse]\nvariance = 1\n")); });
  CHECK(msg.rfind("bad.toml:10: ", 0) == 0);
  CHECK(msg.find("policy.reinforse") != std::string::npos);
  // a mistyped key in another learner's table fails too, before any run
  msg = test::input_error_of(
      [&] { load(dmp_file(backend, "[policy.reinforce]\nvarience = 1e-5\n")); });
  CHECK(msg.rfind("bad.toml:11: ", 0) == 0);
  CHECK(msg.find("varience") != std::string::npos);
  // and in another learner's [learner.<name>] table
  msg = test::input_error_of([&] { load(dmp_file(backend, "[learner.fd]\ndelat = 0.1\n")); });
  CHECK(msg.rfind("bad.toml:11: ", 0) == 0);
  CHECK(msg.find("delat") != std::string::npos);
  // out of range
  msg =
      test::input_error_of([&] { load(dmp_file(backend, "[policy.reinforce]\nvariance = -1\n")); });
  CHECK(msg.rfind("bad.toml:11: ", 0) == 0);
  // the exploration space is the learner's to choose
  msg = test::input_error_of([&] { load(dmp_file(backend, "exploration = 1\n")); });
  CHECK(msg.rfind("bad.toml:10: ", 0) == 0);
  CHECK(msg.find("'exploration'") != std::string::npos);
  msg = test::input_error_of([&] { load(dmp_file(backend, "[policy.pi2]\nexploration = 2\n")); });
  CHECK(msg.rfind("bad.toml:11: ", 0) == 0);
}

}  // namespace peglab
