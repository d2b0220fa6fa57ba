#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "input_error.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/core/params.hpp"

namespace peglab {
namespace {

ParamSet sample() {
  return ParamSet("task 'demo'", {real_param("length", 4.0, 0.1, 20.0, "length [m]"),
                                  integer_param("steps", 300, 1, 1000, "steps"),
                                  bool_param("verbose", false, "talk")});
}

}  // namespace

TEST_CASE("params_start_at_their_defaults") {
  const ParamSet p = sample();
  CHECK(p.real("length") == 4.0);
  CHECK(p.integer("steps") == 300);
  CHECK_FALSE(p.boolean("verbose"));
}

TEST_CASE("params_accept_values_in_range_from_text") {
  ParamSet p = sample();
  p.set_from_string("length", "2.5");
  p.set_from_string("steps", "12");
  p.set_from_string("verbose", "true");
  CHECK(p.real("length") == 2.5);
  CHECK(p.integer("steps") == 12);
  CHECK(p.boolean("verbose"));
}

TEST_CASE("params_reject_out_of_range_naming_key_and_range") {
  ParamSet p = sample();
  const std::string msg = test::input_error_of([&] { p.set("length", 30.0); });
  CHECK(msg.find("length") != std::string::npos);
  CHECK(msg.find("[0.1, 20]") != std::string::npos);
  CHECK(p.real("length") == 4.0);  // unchanged
}

TEST_CASE("params_reject_unknown_keys_listing_the_known_ones") {
  ParamSet p = sample();
  const std::string msg = test::input_error_of([&] { p.set_from_string("lenght", "1"); });
  CHECK(msg.find("lenght") != std::string::npos);
  CHECK(msg.find("length, steps, verbose") != std::string::npos);
}

TEST_CASE("params_reject_nan_non_numbers_and_fractional_integers") {
  ParamSet p = sample();
  CHECK_THROWS_AS(p.set("length", std::nan("")), InputError);
  CHECK_THROWS_AS(p.set_from_string("length", "abc"), InputError);
  CHECK_THROWS_AS(p.set_from_string("length", "1.5x"), InputError);
  CHECK_THROWS_AS(p.set("steps", 2.5), InputError);
  CHECK_THROWS_AS(p.set_from_string("verbose", "maybe"), InputError);
}

namespace {
// words and lists: a text from its choices, numbers each in range, words from the
// choices, lists of a bounded length; what was set explicitly is known
ParamSet lists() {
  return ParamSet("test", {text_param("engine", "box2d", {"box2d", "bullet"}, "an engine"),
                           reals_param("centres", {0.5}, 0.0, 1.0, 1, 3, "phases"),
                           texts_param("dofs", {"y"}, {"x", "y", "theta"}, 1, 3, "DOFs")});
}
}  // namespace

TEST_CASE("params_words_and_lists_keep_their_defaults_until_set") {
  ParamSet p = lists();
  CHECK(p.text("engine") == "box2d");
  CHECK(p.reals("centres") == std::vector<double>{0.5});
  CHECK(p.texts("dofs") == std::vector<std::string>{"y"});
  CHECK_FALSE(p.is_set("centres"));
  p.set_from_string("engine", "bullet");
  p.set_from_string("centres", "[0.25, 0.75]");
  p.set_from_string("dofs", "x,theta");
  CHECK(p.text("engine") == "bullet");
  CHECK(p.reals("centres") == std::vector<double>{0.25, 0.75});
  CHECK(p.texts("dofs") == std::vector<std::string>{"x", "theta"});
  CHECK(p.is_set("centres"));
  CHECK(p.value_text("centres") == "[0.25, 0.75]");
  p.set_from_string("dofs", "[\"y\", 'theta']");  // TOML-style quotes
  CHECK(p.texts("dofs") == std::vector<std::string>{"y", "theta"});
  CHECK(p.describe().find("default [y]") != std::string::npos);
}

TEST_CASE("params_words_and_lists_reject_what_their_spec_does_not_allow") {
  ParamSet p = lists();
  std::string msg = test::input_error_of([&] { p.set_text("engine", "ode"); });
  CHECK(msg.find("unknown value 'ode'; known: box2d, bullet") != std::string::npos);
  msg = test::input_error_of([&] { p.set_reals("centres", {0.5, 1.5}); });
  CHECK(msg.find("centres") != std::string::npos);
  CHECK(msg.find("out of range [0, 1]") != std::string::npos);
  msg = test::input_error_of([&] { p.set_reals("centres", {}); });
  CHECK(msg.find("holds 0 values") != std::string::npos);
  msg = test::input_error_of([&] { p.set_texts("dofs", {"x", "y", "theta", "x"}); });
  CHECK(msg.find("1..3") != std::string::npos);
  CHECK_THROWS_AS(p.set_from_string("centres", "[0.5, abc]"), InputError);
  CHECK_THROWS_AS(p.set_reals("centres", {std::nan("")}), InputError);
  CHECK(p.reals("centres") == std::vector<double>{0.5});  // unchanged by every refusal
  // reading a parameter as another kind is the caller's mistake, not the user's
  CHECK_THROWS_AS((void)p.real("engine"), RunError);
  CHECK_THROWS_AS((void)p.texts("centres"), RunError);
}

}  // namespace peglab
