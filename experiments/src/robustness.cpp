#include "peglab/experiments/robustness.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "peglab/core/errors.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/experiments/learning.hpp"
#include "peglab/experiments/settings.hpp"

namespace peglab {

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
  const auto magnitudes = file.reals(t, "magnitudes");
  if (!magnitudes) throw InputError(file.where(t, "") + "[" + t + "] needs 'magnitudes'");
  for (std::size_t i = 0; i < magnitudes->size(); ++i) {
    const double m = (*magnitudes)[i];
    if (!(m >= 0.0) || !std::isfinite(m) || (i > 0 && !(m > (*magnitudes)[i - 1]))) {
      throw InputError(file.where(t, "magnitudes") +
                       "magnitudes must be finite, >= 0 and increasing");
    }
  }
  spec.magnitudes = *magnitudes;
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
  return spec;
}

double half_success_magnitude(const std::vector<double>& magnitudes,
                              const std::vector<double>& rates) {
  for (std::size_t i = 0; i < rates.size(); ++i) {
    if (rates[i] <= 0.5) {
      if (i == 0) return rates[0] < 0.5 ? 0.0 : magnitudes[0];
      const double f = (rates[i - 1] - 0.5) / (rates[i - 1] - rates[i]);
      return magnitudes[i - 1] + f * (magnitudes[i] - magnitudes[i - 1]);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

int run_robustness(const Catalog& catalog, const RobustnessArgs& args) {
  ExperimentFile file = ExperimentFile::load(args.experiment);
  for (const std::string& assignment : args.sets) file.set(assignment);
  const auto spec = load_disturbance_spec(file);
  if (!spec) {
    throw InputError(args.experiment +
                     ": no [disturbance] table: say what pushes to apply "
                     "(README \"Disturbances\")");
  }
  const LearningProblem problem = load_learning_problem(catalog, file, {});
  Eigen::VectorXd theta = problem.initial;
  if (!args.theta.empty()) {
    if (static_cast<Eigen::Index>(args.theta.size()) != theta.size()) {
      throw InputError(fmt::format("--theta: the {} policy of '{}' has {} parameters, got {}",
                                   problem.policy_name, args.experiment, theta.size(),
                                   args.theta.size()));
    }
    for (std::size_t i = 0; i < args.theta.size(); ++i) {
      if (!std::isfinite(args.theta[i])) throw InputError("--theta: numbers must be finite");
      theta[static_cast<Eigen::Index>(i)] = args.theta[i];
    }
  }
  const std::vector<const BackendEntry*> backends =
      chosen_backends(catalog.backends, args.backends, "push on");
  std::FILE* csv = nullptr;
  if (!args.out.empty()) {
    csv = std::fopen(args.out.c_str(), "w");
    if (csv == nullptr) throw InputError("--out '" + args.out + "': cannot write this file");
  }
  if (args.check) {
    if (csv != nullptr) std::fclose(csv);
    fmt::print("{}: ok ({} magnitudes x {} samples on {} engine(s))\n", args.experiment,
               spec->magnitudes.size(), spec->samples, backends.size());
    return 0;
  }
  if (csv != nullptr) {
    fmt::print(csv, "backend,magnitude,samples,successes,diverged,wilson_low,wilson_high\n");
  }
  const DisturbanceSpec& s = *spec;
  fmt::print(
      "robustness of the {} policy of '{}' ({} on task {}), theta ({}):\n", problem.policy_name,
      args.experiment,
      s.kind == DisturbanceKind::impulse ? "velocity impulses [m/s]"
      : s.kind == DisturbanceKind::noise
          ? std::string("execution noise, sigma [N] of each force component per control step")
          : fmt::format("force pulses of {} s [N]", s.duration),
      problem.task_name, fmt::join(theta, ", "));
  if (s.kind == DisturbanceKind::noise) {
    fmt::print("  at every control step; {} episodes per magnitude, draw seed {}\n", s.samples,
               s.seed);
  } else {
    fmt::print(
        "  {} per episode, direction {}, {} {}..{} s; {} episodes per magnitude, draw seed {}\n",
        s.count, s.lateral ? "lateral (+-x)" : "uniform on the circle",
        s.at_first_contact ? "delay after the first contact" : "time", s.window_start, s.window_end,
        s.samples, s.seed);
  }
  for (const BackendEntry* b : backends) {
    std::vector<int> successes(s.magnitudes.size(), 0), diverged(s.magnitudes.size(), 0);
    // one world per magnitude; each count is a sum over samples, so the order is free
    tbb::parallel_for(std::size_t{0}, s.magnitudes.size(), [&](std::size_t i) {
      ProblemRollouts rollouts(problem, b);
      for (int j = 0; j < s.samples; ++j) {
        rollouts.set_disturbances(draw_disturbances(s, s.magnitudes[i], j,
                                                    problem.task->episode().horizon,
                                                    problem.task->episode().control_period));
        (void)rollouts.run(theta, StreamKey{problem.seed}, /*noise_free=*/true);
        successes[i] += rollouts.succeeded() ? 1 : 0;
        diverged[i] += rollouts.trajectory().diverged ? 1 : 0;
      }
    });
    fmt::print("{}:\n  {:>10} {:>9} {:>18} {:>9}\n", b->name, "magnitude", "success", "Wilson 95%",
               "diverged");
    std::vector<double> rates;
    for (std::size_t i = 0; i < s.magnitudes.size(); ++i) {
      const auto [lo, hi] = wilson_interval(successes[i], s.samples);
      rates.push_back(static_cast<double>(successes[i]) / s.samples);
      fmt::print("  {:>10.4g} {:>5}/{:<3} [{:.3f}, {:.3f}] {:>9}\n", s.magnitudes[i], successes[i],
                 s.samples, lo, hi, diverged[i]);
      if (csv != nullptr) {
        fmt::print(csv, "{},{},{},{},{},{},{}\n", b->name, s.magnitudes[i], s.samples, successes[i],
                   diverged[i], lo, hi);
      }
    }
    const double half = half_success_magnitude(s.magnitudes, rates);
    if (std::isnan(half)) {
      fmt::print("  50% success: above the grid (still more than half at {:.4g})\n",
                 s.magnitudes.back());
    } else if (half == 0.0) {
      fmt::print("  50% success: below the grid (less than half at {:.4g})\n",
                 s.magnitudes.front());
    } else {
      fmt::print("  50% success at magnitude {:.4g}\n", half);
    }
  }
  if (csv != nullptr) {
    if (std::fclose(csv) != 0) throw RunError("cannot write '" + args.out + "'");
    fmt::print("table: {}\n", args.out);
  }
  return 0;
}

}  // namespace peglab
