#include <doctest/doctest.h>

#include "peglab/core/errors.hpp"
#include "peglab/learners/builtin.hpp"
#include "peglab/learners/finite_differences.hpp"
#include "peglab/learners/pi2.hpp"
#include "peglab/learners/reinforce.hpp"

namespace peglab {

TEST_CASE("builtin_learners_are_registered_and_made_from_their_params") {
  Registry<LearnerEntry> registry{"learner"};
  register_builtin_learners(registry);
  CHECK(registry.known_names() == "cem, cmaes, fd, pi2, pibb, reinforce");
  // what each needs of its rollouts (the caller sets the policy's exploration from it)
  CHECK(registry.at("fd").needs == SampleNeeds::cost);
  CHECK(registry.at("reinforce").needs == SampleNeeds::score);
  CHECK(registry.at("pi2").needs == SampleNeeds::parameter_noise);
  CHECK(registry.at("pibb").needs == SampleNeeds::cost);  // they explore by sampling theta
  CHECK(registry.at("cem").needs == SampleNeeds::cost);
  LearnerSetup setup;
  setup.initial = Eigen::Vector2d(1.5, 0.0);
  setup.groups = {1, 1};
  setup.key = learner_stream_key(7, 0);
  for (const LearnerEntry& entry : registry.entries()) {
    const std::unique_ptr<Learner> learner = entry.make(entry.default_params(), setup);
    REQUIRE(learner != nullptr);
    CHECK(learner->name() == entry.name);
    CHECK(learner->parameters() == setup.initial);
    CHECK_FALSE(learner->ask().empty());
    CHECK(learner->iteration() == 0);
  }
}

TEST_CASE("builtin_learner_params_reach_the_config") {
  Registry<LearnerEntry> registry{"learner"};
  register_builtin_learners(registry);
  LearnerSetup setup;
  setup.initial = Eigen::Vector2d::Zero();
  ParamSet fd = registry.at("fd").default_params();
  fd.set("rollouts_per_estimate", 3);
  fd.set("perturbation", 1);
  fd.set("perturbation_count", 4);
  const auto learner = registry.at("fd").make(fd, setup);
  CHECK(learner->ask().size() == 2u * 4u * 3u);
  ParamSet reinforce = registry.at("reinforce").default_params();
  reinforce.set("batch_size", 7);
  CHECK(registry.at("reinforce").make(reinforce, setup)->ask().size() == 7u);
  CHECK_THROWS_AS(reinforce.set("baseline", 3), InputError);  // out of range
  // max_step reaches the learner: a long step from theta = 0 is cut to 0.25
  reinforce.set("batch_size", 1);
  reinforce.set("learning_rate", 1.0);
  reinforce.set("baseline", 0);
  reinforce.set("max_step", 0.25);
  RolloutSample sample;
  sample.cost = 4.0;
  sample.score = Eigen::Vector2d(3.0, 4.0);
  CHECK(registry.at("reinforce").make(reinforce, setup)->tell({sample}).update.norm() ==
        doctest::Approx(0.25));
  ParamSet pi2 = registry.at("pi2").default_params();
  CHECK(pi2.real("h") == 10.0);
  CHECK_FALSE(pi2.has("control_cost"));  // R comes from the cost ([cost]), via the setup
  setup.groups = {3};                    // does not fit 2 parameters
  CHECK_THROWS_AS(registry.at("pi2").make(pi2, setup), InputError);
  ParamSet bad_fd = registry.at("fd").default_params();
  bad_fd.set("perturbation_count", 1);  // < 2 parameters
  CHECK_THROWS_AS(registry.at("fd").make(bad_fd, setup), InputError);
}

}  // namespace peglab
