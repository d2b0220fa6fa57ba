// The engine-free parts of disturbances: draws (common random numbers), Wilson intervals,
// the 50%-success magnitude, the [disturbance] table. The physics is
// tests/backends/disturbance_test.cpp, on every engine.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "input_error.hpp"
#include "peglab/core/disturbance.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/experiments/disturbances.hpp"
#include "peglab/experiments/experiment_file.hpp"

namespace peglab {

TEST_CASE("disturbance_draws_are_common_random_numbers") {
  DisturbanceSpec spec;
  spec.count = 2;
  spec.window_start = 0.5;
  spec.window_end = 1.5;
  const auto small = draw_disturbances(spec, 0.1, 3);
  const auto large = draw_disturbances(spec, 4.0, 3);
  REQUIRE(small.size() == 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    // episode 3 sees the same directions and times at every magnitude
    CHECK(small[i].direction == large[i].direction);
    CHECK(small[i].time == large[i].time);
    CHECK(small[i].magnitude == 0.1);
    CHECK(large[i].magnitude == 4.0);
    CHECK(small[i].time >= 0.5);
    CHECK(small[i].time <= 1.5);
  }
  CHECK(small[0].direction != small[1].direction);
  CHECK(draw_disturbances(spec, 0.1, 4)[0].time != small[0].time);  // another episode
  // lateral: only +x or -x, and the times do not move when the direction rule changes
  spec.lateral = true;
  int left = 0;
  for (int j = 0; j < 40; ++j) {
    const Disturbance d = draw_disturbances(spec, 1.0, j)[0];
    CHECK((d.direction == 0.0 || d.direction == std::numbers::pi));
    left += d.direction == std::numbers::pi ? 1 : 0;
  }
  CHECK(left > 5);
  CHECK(left < 35);
  CHECK(draw_disturbances(spec, 0.1, 3)[0].time == small[0].time);
}

TEST_CASE("execution_noise_is_a_gaussian_force_pulse_per_control_step_on_one_path") {
  DisturbanceSpec spec;
  spec.kind = DisturbanceKind::noise;
  CHECK_THROWS_AS(draw_disturbances(spec, 1.0, 0), RunError);  // needs the episode
  const auto small = draw_disturbances(spec, 0.1, 2, 400, 0.02);
  const auto large = draw_disturbances(spec, 3.0, 2, 400, 0.02);
  REQUIRE(small.size() == 400u);
  double sum_x = 0.0, sum_xx = 0.0, sum_xy = 0.0;
  for (std::size_t t = 0; t < small.size(); ++t) {
    CHECK(small[t].kind == DisturbanceKind::force_pulse);
    CHECK(small[t].time == doctest::Approx(0.02 * static_cast<double>(t)));
    CHECK(small[t].duration == 0.02);
    CHECK(small[t].direction == large[t].direction);  // the same path at every sigma
    CHECK(large[t].magnitude == doctest::Approx(30.0 * small[t].magnitude));
    const double fx = large[t].magnitude * std::cos(large[t].direction) / 3.0;
    const double fy = large[t].magnitude * std::sin(large[t].direction) / 3.0;
    sum_x += fx;
    sum_xx += fx * fx;
    sum_xy += fx * fy;
  }
  // components N(0, 1) after dividing by sigma: mean within 4 standard errors of 0 (SE
  // 1/sqrt(400) = 0.05), variance within 4 SE (sqrt(2/400) = 0.071) of 1, uncorrelated
  CHECK(std::abs(sum_x / 400.0) < 0.2);
  CHECK(std::abs(sum_xx / 400.0 - 1.0) < 0.28);
  CHECK(std::abs(sum_xy / 400.0) < 0.2);
  CHECK(draw_disturbances(spec, 0.1, 3, 400, 0.02)[0].direction != small[0].direction);
}

TEST_CASE("the_disturbance_table_is_checked_with_file_line_and_key") {
  const auto spec = load_disturbance_spec(ExperimentFile::parse(
      "[disturbance]\nkind = \"force\"\nmagnitudes = [0, 1, 2]\nduration = 0.2\n"
      "direction = \"lateral\"\ntiming = \"first_contact\"\nwindow = [0.0, 0.1]\nsamples = 8\n",
      "d.toml"));
  REQUIRE(spec.has_value());
  CHECK(spec->kind == DisturbanceKind::force_pulse);
  CHECK(spec->magnitudes.size() == 3u);
  CHECK(spec->duration == 0.2);
  CHECK(spec->lateral);
  CHECK(spec->at_first_contact);
  CHECK(spec->samples == 8);
  CHECK_FALSE(load_disturbance_spec(ExperimentFile::parse("[task]\nhorizon = 3\n", "n.toml")));
  const auto refusal = [](const std::string& text) {
    return test::input_error_of(
        [&] { (void)load_disturbance_spec(ExperimentFile::parse(text, "d.toml")); });
  };
  CHECK(refusal("[disturbance]\nkind = \"kick\"\nmagnitudes = [1]\n").find("d.toml:2:") == 0);
  CHECK(refusal("[disturbance]\nmagnitudes = [2, 1]\n").find("increasing") != std::string::npos);
  CHECK(refusal("[disturbance]\nkind = \"impulse\"\n").find("needs 'magnitudes'") !=
        std::string::npos);
  CHECK(refusal("[disturbance]\nmagnitudes = [1]\nwindow = [2, 1]\n").find("d.toml:3:") == 0);
  CHECK(refusal("[disturbance]\nmagnitudes = [1]\nsize = 3\n").find("size") != std::string::npos);
  // execution noise: timing keys have no meaning and are refused where they stand
  const auto noise = load_disturbance_spec(
      ExperimentFile::parse("[disturbance]\nkind = \"noise\"\nmagnitudes = [0, 0.1]\n", "d.toml"));
  REQUIRE(noise.has_value());
  CHECK(noise->kind == DisturbanceKind::noise);
  CHECK(refusal("[disturbance]\nkind = \"noise\"\nmagnitudes = [1]\nwindow = [0, 1]\n") ==
        "d.toml:4: 'window' does not apply to kind \"noise\" (a force with "
        "N(0, sigma^2) components at every control step)");
}

}  // namespace peglab
