#include "peglab/experiments/refine.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>

#include "peglab/core/errors.hpp"
#include "peglab/core/thread_annotations.hpp"
#include "peglab/experiments/settings.hpp"

namespace peglab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A World that moves the start of every dynamic body it is given, then forwards.
class PerturbedWorld final : public World {
 public:
  PerturbedWorld(std::unique_ptr<World> inner, double eps, const StreamKey& key)
      : inner_(std::move(inner)), eps_(eps), rng_(key) {}

  BodyId add_body(const BodyDef& def) override {
    if (def.type != BodyType::dynamic) return inner_->add_body(def);
    BodyDef moved = def;
    moved.pose.x += eps_ * (2.0 * rng_.uniform() - 1.0);
    moved.pose.y += eps_ * (2.0 * rng_.uniform() - 1.0);
    moved.pose.theta += eps_ * (2.0 * rng_.uniform() - 1.0);
    return inner_->add_body(moved);
  }
  void set_gravity(Vec2 g) override { inner_->set_gravity(g); }
  void apply_wrench(BodyId id, const Wrench& w) override { inner_->apply_wrench(id, w); }
  void step(double dt) override { inner_->step(dt); }
  Pose pose(BodyId id) const override { return inner_->pose(id); }
  Twist velocity(BodyId id) const override { return inner_->velocity(id); }
  ContactSummary contact_summary() const override { return inner_->contact_summary(); }
  void contacts(std::vector<ContactPoint>& out) const override { inner_->contacts(out); }
  void reset() override { inner_->reset(); }
  const Capabilities& capabilities() const override { return inner_->capabilities(); }
  std::size_t body_count() const override { return inner_->body_count(); }

 private:
  std::unique_ptr<World> inner_;
  double eps_;
  RandomStream rng_;
};

Outcome outcome_of(const StudyEpisode& e) {
  if (e.trajectory.diverged) return Outcome::diverged;
  return e.success ? Outcome::success : Outcome::failure;
}

double pose_gap(const State& a, const State& b) { return (a.head<3>() - b.head<3>()).norm(); }

double max_penetration(const Trajectory& tr) {
  double deepest = 0.0;
  for (int t = 0; t < tr.steps; ++t) {
    deepest = std::max(deepest, tr.contacts[static_cast<std::size_t>(t)].max_penetration);
  }
  return deepest;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One episode's result as the analysis keeps it.
struct Kept {
  Trajectory trajectory;  // only for the unperturbed episode
  Outcome outcome = Outcome::failure;
  State final_state = State::Zero();
};

void analyse(EngineLadder& e, const std::vector<Kept>& main_runs,
             const std::vector<std::vector<Kept>>& perturbed, const RefinementSettings& s) {
  const std::size_t n = e.rungs.size();
  const std::size_t f = n - 1;
  for (std::size_t k = 0; k < n; ++k) {
    Rung& r = e.rungs[k];
    r.deviation = trajectory_distance(main_runs[k].trajectory, main_runs[f].trajectory);
    if (k + 1 < n) {
      r.step_difference = trajectory_distance(main_runs[k].trajectory, main_runs[k + 1].trajectory);
    }
    r.perturbed = static_cast<int>(perturbed[k].size());
    for (const Kept& p : perturbed[k]) {
      r.perturbed_successes += p.outcome == Outcome::success;
      r.perturbed_outcome_changes += p.outcome != r.outcome;
      r.perturbed_spread = std::max(r.perturbed_spread, pose_gap(p.final_state, r.final_state));
    }
  }
  for (std::size_t k = 0; k + 2 < n; ++k) {
    const double d0 = e.rungs[k].step_difference, d1 = e.rungs[k + 1].step_difference;
    if (std::isfinite(d0) && std::isfinite(d1) && d0 > 0.0 && d1 > 0.0) {
      e.rungs[k].order = std::log(d0 / d1) / std::log(e.rungs[k].dt / e.rungs[k + 1].dt);
    }
  }
  // the coarsest rung from which every finer one ends as the finest does
  const Outcome finest = e.rungs[f].outcome;
  std::size_t settled = f;
  while (settled > 0 && e.rungs[settled - 1].outcome == finest) --settled;
  // ... and also stays within the tolerance of it
  std::size_t converged = f;
  while (converged > 0 && e.rungs[converged - 1].outcome == finest &&
         e.rungs[converged - 1].deviation <= s.tolerance) {
    --converged;
  }
  const bool found = converged < f && finest != Outcome::diverged;
  e.converged_index = found ? static_cast<int>(converged) : -1;
  std::vector<double> orders;
  for (std::size_t k = settled; k < n; ++k) {
    if (std::isfinite(e.rungs[k].order)) orders.push_back(e.rungs[k].order);
  }
  e.order = median(orders);

  const Rung& last = e.rungs[f];
  const Rung& second = e.rungs[f - 1];
  if (second.outcome != finest) {
    e.verdict = "indeterminate";
    e.reason =
        fmt::format("it never settles: {} at {} substeps, {} at {}", outcome_name(second.outcome),
                    second.substeps, outcome_name(finest), last.substeps);
  } else if (last.perturbed_outcome_changes > 0) {
    e.verdict = "indeterminate";
    e.reason =
        fmt::format("start perturbations of {:g} change the outcome at {} substeps ({} of {})",
                    s.perturbation, last.substeps, last.perturbed_outcome_changes, last.perturbed);
  } else if (last.perturbed > 0 && last.perturbed_spread > s.tolerance) {
    e.verdict = "indeterminate";
    e.reason = fmt::format(
        "start perturbations of {:g} move the final pose by up to {:.3g} (> tolerance {:g}) at "
        "{} substeps",
        s.perturbation, last.perturbed_spread, s.tolerance, last.substeps);
  } else if (found) {
    const Rung& c = e.rungs[converged];
    e.verdict = "converged";
    e.reason = fmt::format(
        "from {} substeps (dt {:.4g} s) every finer step ends {} within {:g} of the finest",
        c.substeps, c.dt, outcome_name(finest), s.tolerance);
  } else {
    e.verdict = "not converged";
    e.reason = finest == Outcome::diverged
                   ? std::string("the finest rung diverged")
                   : fmt::format(
                         "the second finest rung is {:.3g} from the finest (tolerance {:g}): "
                         "refine further",
                         second.deviation, s.tolerance);
  }
}

std::string number_or_dash(double v, const char* format) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return "inf";
  return fmt::format(fmt::runtime(format), v);
}

}  // namespace

const char* outcome_name(Outcome outcome) {
  switch (outcome) {
    case Outcome::success:
      return "success";
    case Outcome::failure:
      return "failure";
    case Outcome::diverged:
      return "diverged";
  }
  return "?";
}

std::vector<int> default_substep_ladder() { return {1, 2, 4, 8, 16, 32, 64, 128, 256}; }

double trajectory_distance(const Trajectory& a, const Trajectory& b) {
  if (a.diverged || b.diverged) return kInf;
  const int common = std::min(a.steps, b.steps);
  double largest = 0.0;
  for (int t = 0; t <= common; ++t) {
    const auto i = static_cast<std::size_t>(t);
    largest = std::max(largest, pose_gap(a.states[i], b.states[i]));
  }
  return largest;
}

double impact_speed(const Trajectory& tr) {
  double fastest = 0.0;
  for (int t = 0; t < tr.steps; ++t) {
    const auto i = static_cast<std::size_t>(t);
    if (tr.contacts[i].count > 0) {
      fastest = std::max(fastest, std::hypot(tr.states[i][3], tr.states[i][4]));
    }
  }
  return fastest;
}

std::unique_ptr<World> perturbed_world(std::unique_ptr<World> world, double eps,
                                       const StreamKey& key) {
  return std::make_unique<PerturbedWorld>(std::move(world), eps, key);
}

std::unique_ptr<World> ladder_world(std::unique_ptr<World> world, double eps, std::uint64_t stream,
                                    int substeps, int sample) {
  if (!(eps > 0.0)) return world;
  return perturbed_world(std::move(world), eps,
                         StreamKey{stream, static_cast<std::uint64_t>(substeps), 1,
                                   static_cast<std::uint64_t>(sample)});
}

void validate_ladder(const std::vector<int>& ladder, const EpisodeSpec* episode) {
  if (ladder.size() < 2) throw InputError("refinement needs at least two physics steps");
  for (std::size_t k = 0; k < ladder.size(); ++k) {
    if (ladder[k] < 1 || ladder[k] > kMaxSubsteps || (k > 0 && ladder[k] <= ladder[k - 1])) {
      throw InputError(
          fmt::format("refinement substeps must increase strictly, each in [1, {}]", kMaxSubsteps));
    }
  }
  if (episode != nullptr && episode->physics_steps(ladder.back()) > EpisodeSpec::kMaxPhysicsSteps) {
    throw InputError(fmt::format(
        "a rollout of {} control steps x {} substeps is {} physics steps, more than the {} "
        "allowed",
        episode->horizon, ladder.back(), episode->physics_steps(ladder.back()),
        EpisodeSpec::kMaxPhysicsSteps));
  }
}

void validate_refinement(const RefinementSettings& s) {
  validate_ladder(s.substeps);
  if (!(s.tolerance > 0.0) || !std::isfinite(s.tolerance)) {
    throw InputError("refinement tolerance must be finite and > 0");
  }
  if (!(s.perturbation >= 0.0) || !std::isfinite(s.perturbation) || s.samples < 0) {
    throw InputError("refinement perturbation must be finite and >= 0, samples >= 0");
  }
}

namespace {

// Every episode of the study (engine x rung x sample), in parallel; each result in its slot
std::vector<Kept> run_episodes(const std::vector<std::string>& backends,
                               const RefinementSettings& settings, const EpisodeRunner& run) {
  const std::vector<int>& ladder = settings.substeps;
  const std::size_t rungs = ladder.size();
  const std::size_t per_rung = 1 + static_cast<std::size_t>(std::max(0, settings.samples));
  std::vector<Kept> kept(backends.size() * rungs * per_rung);
  tbb::task_arena arena(std::max(1, settings.jobs));
  std::exception_ptr failure;
  std::mutex failure_mutex;
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, kept.size(), [&](std::size_t job) {
      const std::size_t sample = job % per_rung;
      const std::size_t rung = (job / per_rung) % rungs;
      const std::size_t engine = job / (per_rung * rungs);
      try {
        StudyEpisode e = run(backends[engine], ladder[rung],
                             sample == 0 ? 0.0 : settings.perturbation, static_cast<int>(sample));
        Kept& k = kept[job];
        k.outcome = outcome_of(e);
        k.final_state = e.trajectory.final_state();
        if (sample == 0) k.trajectory = std::move(e.trajectory);
        tsan_release(&kept);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    });
  });
  tsan_acquire(&kept);  // the join above, made visible to ThreadSanitizer
  if (failure) std::rethrow_exception(failure);
  return kept;
}

// Per rung, the distance between every pair of engines and whether their outcomes agree
void compare_engines(RefinementStudy& study, const std::vector<std::vector<Kept>>& main_runs) {
  const std::size_t engines = main_runs.size();
  for (std::size_t a = 0; a < engines; ++a) {
    for (std::size_t c = a + 1; c < engines; ++c) {
      study.pairs.emplace_back(static_cast<int>(a), static_cast<int>(c));
    }
  }
  for (std::size_t k = 0; k < study.settings.substeps.size(); ++k) {
    std::vector<double> row;
    double largest = 0.0;
    bool agree = true;
    for (const auto& [a, c] : study.pairs) {
      const auto ai = static_cast<std::size_t>(a), ci = static_cast<std::size_t>(c);
      row.push_back(trajectory_distance(main_runs[ai][k].trajectory, main_runs[ci][k].trajectory));
      largest = std::max(largest, row.back());
      agree = agree && main_runs[ai][k].outcome == main_runs[ci][k].outcome;
    }
    study.pair_distance.push_back(std::move(row));
    study.cross_engine.push_back(largest);
    study.outcomes_agree.push_back(agree);
  }
}

}  // namespace

RefinementStudy run_refinement(const std::vector<std::string>& backends,
                               const RefinementSettings& settings, const EpisodeRunner& run,
                               double control_period, double clearance) {
  validate_refinement(settings);
  if (backends.empty()) throw InputError("refinement needs at least one backend");
  const std::vector<int>& ladder = settings.substeps;
  const std::size_t rungs = ladder.size();
  const std::size_t per_rung = 1 + static_cast<std::size_t>(std::max(0, settings.samples));
  std::vector<Kept> kept = run_episodes(backends, settings, run);
  RefinementStudy study;
  study.settings = settings;
  study.control_period = control_period;
  study.clearance = clearance;
  std::vector<std::vector<Kept>> main_runs(backends.size());
  for (std::size_t b = 0; b < backends.size(); ++b) {
    EngineLadder e;
    e.backend = backends[b];
    std::vector<std::vector<Kept>> perturbed(rungs);
    for (std::size_t k = 0; k < rungs; ++k) {
      const std::size_t base = (b * rungs + k) * per_rung;
      Kept& m = kept[base];
      Rung r;
      r.substeps = ladder[k];
      r.dt = control_period / ladder[k];
      r.outcome = m.outcome;
      r.diverged_at = m.trajectory.diverged_at;
      r.final_state = m.final_state;
      r.impact_speed = impact_speed(m.trajectory);
      r.max_penetration = max_penetration(m.trajectory);
      e.rungs.push_back(r);
      for (std::size_t s = 1; s < per_rung; ++s) perturbed[k].push_back(std::move(kept[base + s]));
      main_runs[b].push_back(std::move(m));
    }
    analyse(e, main_runs[b], perturbed, settings);
    study.engines.push_back(std::move(e));
  }
  compare_engines(study, main_runs);
  return study;
}

std::string describe_study(const RefinementStudy& st) {
  std::string out;
  const RefinementSettings& s = st.settings;
  for (const EngineLadder& e : st.engines) {
    out += fmt::format("{}: {} - {}", e.backend, e.verdict, e.reason);
    out += std::isnan(e.order) ? "\n" : fmt::format("; observed order {:.2f}\n", e.order);
    out +=
        fmt::format("  {:>8} {:>10} {:>9} {:>9} {:>9} {:>8} {:>10} {:>10} {:>6} {:>8} {:>9}",
                    "substeps", "dt [s]", "outcome", "x [m]", "y [m]", "theta", "deviation",
                    "step diff", "order", st.clearance > 0 ? "v dt/gap" : "v dt [m]", "pen. [m]");
    out += s.samples > 0 ? fmt::format("  perturbed ({:g}, {} each)\n", s.perturbation, s.samples)
                         : "\n";
    for (std::size_t k = 0; k < e.rungs.size(); ++k) {
      const Rung& r = e.rungs[k];
      const double travel = r.impact_speed * r.dt;
      out += fmt::format(
          "  {:>8} {:>10.4g} {:>9} {:>9.4f} {:>9.4f} {:>8.4f} {:>10} {:>10} {:>6} {:>8.3g} "
          "{:>9.3g}",
          r.substeps, r.dt, outcome_name(r.outcome), r.final_state[0], r.final_state[1],
          r.final_state[2], number_or_dash(r.deviation, "{:.3g}"),
          number_or_dash(r.step_difference, "{:.3g}"), number_or_dash(r.order, "{:.2f}"),
          st.clearance > 0 ? travel / st.clearance : travel, r.max_penetration);
      if (r.perturbed > 0) {
        out +=
            fmt::format("  {}/{} succeed, {} change outcome, spread {:.3g}", r.perturbed_successes,
                        r.perturbed, r.perturbed_outcome_changes, r.perturbed_spread);
      }
      out += static_cast<int>(k) == e.converged_index ? "  <- converged\n" : "\n";
    }
  }
  if (st.engines.size() > 1) {
    out += "largest difference between engines over the episode [m, rad]:\n";
    out += fmt::format("  {:>8}", "substeps");
    for (const auto& [a, c] : st.pairs) {
      out += fmt::format(" {:>15}", st.engines[static_cast<std::size_t>(a)].backend + "-" +
                                        st.engines[static_cast<std::size_t>(c)].backend);
    }
    out += fmt::format(" {:>9}  outcomes\n", "largest");
    for (std::size_t k = 0; k < st.cross_engine.size(); ++k) {
      out += fmt::format("  {:>8}", st.settings.substeps[k]);
      for (double d : st.pair_distance[k])
        out += fmt::format(" {:>15}", number_or_dash(d, "{:.3g}"));
      out += fmt::format(" {:>9}  {}\n", number_or_dash(st.cross_engine[k], "{:.3g}"),
                         st.outcomes_agree[k] ? "same" : "differ");
    }
  }
  out += fmt::format(
      "deviation: largest pose distance (x, y, theta) over the episode from the engine's finest "
      "run; step diff: the same to the next finer run; order: log(diff ratio)/log(dt ratio); "
      "{}; tolerance {:g}\n",
      st.clearance > 0 ? fmt::format("v dt/gap: impact speed x dt over the task's clearance {:g} m",
                                     st.clearance)
                       : "v dt: impact speed x dt",
      s.tolerance);
  return out;
}

std::string study_csv(const RefinementStudy& st) {
  std::string out =
      "backend,substeps,dt,outcome,diverged_at,x,y,theta,vx,vy,omega,deviation,step_difference,"
      "order,impact_speed,impact_travel,clearance,max_penetration,perturbed,perturbed_successes,"
      "perturbed_outcome_changes,perturbed_spread,converged_substeps,verdict\n";
  for (const EngineLadder& e : st.engines) {
    for (const Rung& r : e.rungs) {
      const State& f = r.final_state;
      out += fmt::format(
          "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", e.backend,
          r.substeps, r.dt, outcome_name(r.outcome), r.diverged_at, f[0], f[1], f[2], f[3], f[4],
          f[5], r.deviation, r.step_difference, r.order, r.impact_speed, r.impact_speed * r.dt,
          st.clearance, r.max_penetration, r.perturbed, r.perturbed_successes,
          r.perturbed_outcome_changes, r.perturbed_spread, e.converged_substeps(), e.verdict);
    }
  }
  return out;
}

}  // namespace peglab
