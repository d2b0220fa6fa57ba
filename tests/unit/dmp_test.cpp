#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "peglab/core/errors.hpp"
#include "peglab/policies/builtin.hpp"
#include "peglab/policies/dmp.hpp"

namespace peglab {
namespace {

EpisodeSpec episode() {
  EpisodeSpec e;
  e.initial_state << 0.0, 4.0, 0.0, 0.0, 0.0, 0.0;
  e.goal << 0.0, -9.0, -std::numbers::pi / 2, 0.0, 0.0, 0.0;
  e.horizon = 300;
  e.control_period = 0.02;
  return e;
}

}  // namespace

TEST_CASE("dmp_phase_starts_at_one_and_reaches_final_phase_at_the_horizon") {
  DmpPolicy dmp{DmpConfig{}};
  dmp.begin_episode(episode());
  CHECK(dmp.phase(0) == 1.0);
  CHECK(dmp.phase(300) == doctest::Approx(0.01).epsilon(1e-12));
  CHECK(dmp.phase(150) == doctest::Approx(0.1).epsilon(1e-12));
}

TEST_CASE("dmp_normalised_activations_sum_to_one_and_peak_at_their_centre") {
  DmpConfig c;
  c.centres = {0.9, 0.5, 0.1};
  c.widths = {20.0, 20.0, 20.0};
  double psi[3];
  DmpPolicy::normalised_activations(c, 0.5, psi);
  CHECK(psi[0] + psi[1] + psi[2] == doctest::Approx(1.0));
  CHECK(psi[1] > psi[0]);
  CHECK(psi[0] == doctest::Approx(psi[2]));
  // eq. 7 by hand for the middle basis
  const double raw0 = std::exp(-20.0 * 0.16), raw1 = 1.0;
  CHECK(psi[1] == doctest::Approx(raw1 / (2 * raw0 + raw1)));
}

TEST_CASE("dmp_activation_guard_gives_zero_when_every_psi_underflows") {
  DmpConfig c;
  c.centres = {0.0};
  c.widths = {1e6};
  double psi[1] = {42.0};
  DmpPolicy::normalised_activations(c, 1.0, psi);  // exp(-1e6) == 0
  CHECK(psi[0] == 0.0);
}

TEST_CASE("dmp_basis_is_scaled_by_phase_and_start_goal_distance") {
  DmpPolicy dmp{DmpConfig{}};
  const EpisodeSpec e = episode();
  dmp.begin_episode(e);
  // one basis function: psi / sum psi = 1, so b = z |s0 - g|
  CHECK(dmp.basis(Dof::y, 0)[0] == doctest::Approx(13.0));
  CHECK(dmp.basis(Dof::theta, 0)[0] == doctest::Approx(std::numbers::pi / 2));
  CHECK(dmp.basis(Dof::x, 0)[0] == 0.0);
  CHECK(dmp.basis(Dof::y, 150)[0] == doctest::Approx(1.3));
}

TEST_CASE("dmp_with_zero_weights_is_the_pd_controller") {
  DmpPolicy dmp{DmpConfig{}};
  PdPolicy pd(1.0, 0.5);
  const EpisodeSpec e = episode();
  dmp.begin_episode(e);
  pd.begin_episode(e);
  RandomStream rng(StreamKey{});
  State s;
  s << 0.3, 2.0, -0.4, 0.1, -1.0, 0.2;
  const Action a = dmp.act(10, s, rng, nullptr);
  const Action b = pd.act(10, s, rng, nullptr);
  CHECK(a[0] == b[0]);
  CHECK(a[1] == b[1]);
  CHECK(a[2] == b[2]);
  CHECK(a[1] == doctest::Approx(-(2.0 + 9.0) - 0.5 * -1.0));
}

TEST_CASE("dmp_forcing_adds_b_transpose_theta") {
  DmpConfig c;
  c.weights = {std::vector<double>{0.0}, std::vector<double>{2.0}, std::vector<double>{-1.0}};
  DmpPolicy dmp{c};
  PdPolicy pd(1.0, 0.5);
  const EpisodeSpec e = episode();
  dmp.begin_episode(e);
  pd.begin_episode(e);
  RandomStream rng(StreamKey{});
  const State s = e.initial_state;
  const Action a = dmp.act(30, s, rng, nullptr);
  const Action b = pd.act(30, s, rng, nullptr);
  const double z = dmp.phase(30);
  CHECK(a[1] - b[1] == doctest::Approx(2.0 * z * 13.0));
  CHECK(a[2] - b[2] == doctest::Approx(-1.0 * z * std::numbers::pi / 2));
}

TEST_CASE("dmp_parameter_exploration_records_noise_and_basis") {
  DmpConfig c;
  c.exploration = Exploration::parameter;
  c.variance = 0.25;
  DmpPolicy dmp{c};
  const EpisodeSpec e = episode();
  dmp.begin_episode(e);
  REQUIRE(dmp.record_width() == 6);  // per DOF: eps (p = 1) then b (p = 1)
  RandomStream rng(StreamKey{3, 0, 0, 0});
  double record[6];
  const Action a = dmp.act(0, e.initial_state, rng, record);
  // a_y = PD + b (0 + eps)
  CHECK(record[3] == doctest::Approx(13.0));
  CHECK(a[1] == doctest::Approx(-13.0 + record[3] * record[2]));
  RandomStream again(StreamKey{3, 0, 0, 0});
  CHECK(record[0] == doctest::Approx(0.5 * again.normal()));
}

TEST_CASE("dmp_unexplored_dof_runs_its_deterministic_dmp") {
  // the seed's eq. 55-57: theta_y and theta_theta are learned with noise, F_x is a plain PD
  for (const Exploration exploration : {Exploration::parameter, Exploration::action}) {
    CAPTURE(static_cast<int>(exploration));
    DmpConfig c;
    c.exploration = exploration;
    c.variance = 0.25;
    c.explored = {false, true, true};
    DmpPolicy dmp{c};
    PdPolicy pd(1.0, 0.5);
    const EpisodeSpec e = episode();
    dmp.begin_episode(e);
    pd.begin_episode(e);
    State s = e.initial_state;
    s[0] = 0.3;  // away from g_x, so the PD part of x is not zero
    RandomStream rng(StreamKey{5, 0, 0, 0});
    double record[6];
    const Action a = dmp.act(10, s, rng, record);
    const Action b = pd.act(10, s, rng, nullptr);
    CHECK(a[0] == b[0]);      // exactly the PD: no noise was added on x
    CHECK(record[0] == 0.0);  // and none recorded
    CHECK(record[2] != 0.0);  // y is explored
    CHECK(a[1] != b[1]);
  }
}

TEST_CASE("dmp_rejects_inconsistent_configs") {
  DmpConfig c;
  c.widths = {1.0, 2.0};
  CHECK_THROWS_AS(DmpPolicy{c}, InputError);
  DmpConfig d;
  d.final_phase = 1.5;
  CHECK_THROWS_AS(DmpPolicy{d}, InputError);
}

TEST_CASE("dmp_spread_bases_span_the_episode_and_cross_at_half_height") {
  DmpConfig c;
  c.weights = {std::vector<double>{0.0}, std::vector<double>{0.7}, std::vector<double>{-0.2}};
  spread_bases(c, 4);
  REQUIRE(c.centres.size() == 4u);
  REQUIRE(c.widths.size() == 4u);
  CHECK(c.centres.front() == 1.0);
  CHECK(c.centres.back() == doctest::Approx(c.final_phase));
  // c_j is the phase at t_j = j T / 3: the ratio of neighbours is constant
  CHECK(c.centres[1] / c.centres[0] == doctest::Approx(c.centres[2] / c.centres[1]));
  for (std::size_t j = 0; j + 1 < 4; ++j) {
    CAPTURE(j);
    const double mid = 0.5 * (c.centres[j] + c.centres[j + 1]);
    const double d = mid - c.centres[j];
    CHECK(std::exp(-c.widths[j] * d * d) == doctest::Approx(0.5));  // half height
  }
  // every basis starts at the DOF's weight
  CHECK(c.weights[1] == std::vector<double>(4, 0.7));
  CHECK(c.weights[2] == std::vector<double>(4, -0.2));
  CHECK_THROWS_AS(spread_bases(c, 1), InputError);
}

TEST_CASE("dmp_with_spread_bases_and_equal_weights_forces_as_one_basis") {
  // the normalised activations sum to 1, so b^T theta = z |s0 - g| theta_d for any p
  Registry<PolicyEntry> policies{"policy"};
  register_builtin_policies(policies);
  ParamSet one = policies.at("dmp").default_params();
  one.set("theta_y", 1.5);
  ParamSet three = one;
  three.set("basis_count", 3);
  DmpPolicy a{dmp_config_from(one)};
  DmpPolicy b{dmp_config_from(three)};
  REQUIRE(b.basis_count() == 3);
  const EpisodeSpec e = episode();
  a.begin_episode(e);
  b.begin_episode(e);
  RandomStream rng(StreamKey{});
  for (const int t : {0, 50, 150, 299}) {
    CAPTURE(t);
    const Action x = a.act(t, e.initial_state, rng, nullptr);
    const Action y = b.act(t, e.initial_state, rng, nullptr);
    CHECK(y[1] == doctest::Approx(x[1]).epsilon(1e-12));
  }
}

}  // namespace peglab
