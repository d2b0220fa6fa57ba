#include <doctest/doctest.h>

#include <numbers>

#include "peglab/core/errors.hpp"
#include "peglab/tasks/peg_insertion.hpp"

namespace peglab {

TEST_CASE("peg_task_parameters_have_defaults_ranges_and_docs") {
  const TaskEntry entry = peg_insertion_task();
  for (const ParamSpec& s : entry.params) {
    CAPTURE(s.name);
    CHECK_FALSE(s.doc.empty());
    CHECK(s.default_value >= s.min);
    CHECK(s.default_value <= s.max);
  }
  ParamSet p = entry.default_params();
  CHECK_THROWS_AS(p.set("slot_width", 100.0), InputError);
}

TEST_CASE("peg_task_rejects_a_peg_wider_than_the_slot") {
  ParamSet p = peg_insertion_task().default_params();
  p.set("peg_width", 1.2);
  CHECK_THROWS_AS(peg_insertion_task().make(p), InputError);
}

TEST_CASE("peg_task_success_needs_the_goal_pose_and_the_lower_end_in_the_slot") {
  const PegInsertionTask task{PegInsertionConfig{}};
  State at_goal = task.episode().goal;
  CHECK(task.success_at(at_goal));
  CHECK(task.lower_end(at_goal).y == doctest::Approx(-11.0));
  State near_goal = at_goal;
  near_goal[1] += 0.4;
  CHECK(task.success_at(near_goal));
  State too_far = at_goal;
  too_far[1] += 0.6;
  CHECK_FALSE(task.success_at(too_far));
  // flat across the mouth: close in y but the end is not inside
  State flat = at_goal;
  flat[1] = -7.5;
  flat[2] = 0.0;
  CHECK_FALSE(task.success_at(flat));
}
}  // namespace peglab
