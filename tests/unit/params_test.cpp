#include <doctest/doctest.h>

#include <cmath>
#include <string>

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
}  // namespace peglab
