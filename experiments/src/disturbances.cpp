#include "peglab/experiments/disturbances.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "peglab/core/errors.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/experiments/learning.hpp"
#include "peglab/experiments/settings.hpp"
#include "peglab/stats/stats.hpp"

namespace peglab {

namespace {

// kind: impulse, force or noise (noise takes no timing keys)
DisturbanceKind read_kind(const ExperimentFile& file, const std::string& t,
                          const std::string& default_kind) {
  DisturbanceSpec spec;
  const std::string kind = file.string(t, "kind").value_or(default_kind);
  if (kind != "impulse" && kind != "force" && kind != "noise") {
    throw InputError(file.where(t, "kind") +
                     "kind must be \"impulse\" (a velocity change, "
                     "magnitudes in m/s), \"force\" (a pulse, in N) or \"noise\" (execution "
                     "noise: sigma [N] of a Gaussian force at every control step)");
  }
  spec.kind = kind == "impulse" ? DisturbanceKind::impulse
              : kind == "force" ? DisturbanceKind::force_pulse
                                : DisturbanceKind::noise;
  if (spec.kind == DisturbanceKind::noise) {
    // noise acts at every control step in every direction: timing keys have no meaning
    for (const char* key : {"duration", "direction", "timing", "window", "count"}) {
      if (file.has_key(t, key)) {
        throw InputError(file.where(t, key) + "'" + key +
                         "' does not apply to kind \"noise\" (a force with N(0, sigma^2) "
                         "components at every control step)");
      }
    }
  }
  return spec.kind;
}

// magnitudes x samples, per policy (and per experiment run of `peglab disturb`)
constexpr double kMaxDisturbanceEpisodes = 100000;

// magnitudes: finite, >= 0, increasing
std::vector<double> read_magnitudes(const ExperimentFile& file, const std::string& t) {
  const auto magnitudes = file.reals(t, "magnitudes");
  if (!magnitudes) throw InputError(file.where(t, "") + "[" + t + "] needs 'magnitudes'");
  for (std::size_t i = 0; i < magnitudes->size(); ++i) {
    const double m = (*magnitudes)[i];
    if (!(m >= 0.0) || !std::isfinite(m) || (i > 0 && !(m > (*magnitudes)[i - 1]))) {
      throw InputError(file.where(t, "magnitudes") +
                       "magnitudes must be finite, >= 0 and increasing");
    }
  }
  return *magnitudes;
}

// duration, direction, timing, window, count, samples and seed
void read_draws(const ExperimentFile& file, const std::string& t, DisturbanceSpec& spec) {
  if (const auto d = file.reals(t, "duration")) {
    if (d->size() != 1 || !((*d)[0] > 0.0) || !((*d)[0] <= 1e3)) {
      throw InputError(file.where(t, "duration") + "duration is one number in (0, 1000] s");
    }
    spec.duration = (*d)[0];
  }
  const std::string direction = file.string(t, "direction").value_or("uniform");
  if (direction != "uniform" && direction != "lateral") {
    throw InputError(file.where(t, "direction") +
                     "direction must be \"uniform\" (on the circle) or \"lateral\" (+-x)");
  }
  spec.lateral = direction == "lateral";
  const std::string timing = file.string(t, "timing").value_or("window");
  if (timing != "window" && timing != "first_contact") {
    throw InputError(file.where(t, "timing") +
                     "timing must be \"window\" (uniform in window, from the start) or "
                     "\"first_contact\" (window is then the delay after the first contact)");
  }
  spec.at_first_contact = timing == "first_contact";
  if (const auto w = file.reals(t, "window")) {
    if (w->size() != 2 || !((*w)[0] >= 0.0) || !((*w)[1] >= (*w)[0]) || !std::isfinite((*w)[1])) {
      throw InputError(file.where(t, "window") + "window is [start, end] with 0 <= start <= end");
    }
    spec.window_start = (*w)[0];
    spec.window_end = (*w)[1];
  }
  const std::int64_t count = file.integer(t, "count").value_or(1);
  const std::int64_t samples = file.integer(t, "samples").value_or(20);
  const std::int64_t seed = file.integer(t, "seed").value_or(1);
  if (count < 1 || count > 100)
    throw InputError(file.where(t, "count") + "count must be in [1, 100]");
  if (samples < 1 || samples > 100000) {
    throw InputError(file.where(t, "samples") + "samples must be in [1, 100000]");
  }
  if (seed < 0) throw InputError(file.where(t, "seed") + "seed must be >= 0");
  spec.count = static_cast<int>(count);
  spec.samples = static_cast<int>(samples);
  spec.seed = static_cast<std::uint64_t>(seed);
}

}  // namespace

std::optional<DisturbanceSpec> load_disturbance_spec(const ExperimentFile& file,
                                                     const std::string& t,
                                                     const std::vector<std::string>& other_keys,
                                                     const std::string& default_kind) {
  if (!file.has_table(t)) return std::nullopt;
  file.require_leaf(t);
  std::vector<std::string> keys = {"kind",   "magnitudes", "duration", "direction", "timing",
                                   "window", "count",      "samples",  "seed"};
  keys.insert(keys.end(), other_keys.begin(), other_keys.end());
  file.require_keys_in(t, keys);
  DisturbanceSpec spec;
  spec.kind = read_kind(file, t, default_kind);
  spec.magnitudes = read_magnitudes(file, t);
  read_draws(file, t, spec);
  // a bound on the whole table's work, per policy: the corpus's 100 magnitudes x 100000
  // samples (10^7 episodes) passed every per-key check
  const double episodes = static_cast<double>(spec.magnitudes.size()) * spec.samples;
  if (episodes > kMaxDisturbanceEpisodes) {
    throw InputError(file.where(t, "samples") +
                     fmt::format("{} magnitudes x {} samples is {:.0f} episodes per policy, more "
                                 "than the {:.0f} allowed: use fewer samples or magnitudes",
                                 spec.magnitudes.size(), spec.samples, episodes,
                                 kMaxDisturbanceEpisodes));
  }
  return spec;
}

std::string describe_disturbances(const DisturbanceSpec& d) {
  if (d.kind == DisturbanceKind::noise) {
    return fmt::format(
        "execution noise: at every control step a force with independent N(0, σ²) components "
        "along x and y, σ the magnitude [N]; {} episodes per magnitude (draw seed {}; the same "
        "noise paths for every σ, policy and engine)",
        d.samples, d.seed);
  }
  return fmt::format(
      "{} per episode, {}, {} {}..{} s; {} episodes per magnitude (draw seed {}; the same draws "
      "for every policy and engine)",
      d.kind == DisturbanceKind::impulse
          ? "velocity impulses [m/s], " + std::to_string(d.count)
          : fmt::format("force pulses of {} s [N], {}", d.duration, d.count),
      d.lateral ? "lateral (±x)" : "directions uniform on the circle",
      d.at_first_contact ? "delay after the first contact" : "at a time in", d.window_start,
      d.window_end, d.samples, d.seed);
}

DisturbedCount count_disturbed(ProblemRollouts& rollouts, const DisturbanceSpec& spec,
                               double magnitude, const Eigen::VectorXd& theta, std::uint64_t seed,
                               const std::atomic<bool>* stop) {
  DisturbedCount c;
  const EpisodeSpec& ep = rollouts.problem().task->episode();
  for (int j = 0; j < spec.samples; ++j) {
    if (stop != nullptr && stop->load()) {
      c.stopped = true;
      return c;
    }
    rollouts.set_disturbances(draw_disturbances(spec, magnitude, j, ep.horizon, ep.control_period));
    (void)rollouts.run(theta, StreamKey{seed}, /*noise_free=*/true);
    c.successes += rollouts.succeeded() ? 1 : 0;
    c.diverged += rollouts.trajectory().diverged ? 1 : 0;
  }
  return c;
}

}  // namespace peglab
