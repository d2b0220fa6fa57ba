#include "peglab/core/rollout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "peglab/core/errors.hpp"
#include "peglab/core/scene_recorder.hpp"

namespace peglab {
namespace {

// Each engine pushes overlapping bodies apart its own way (up to 1.5 m apart on the peg
// task), so a start state in which a dynamic body overlaps another is refused: what would
// be compared is the engines' recovery, not the task.
void check_start_overlaps(const std::vector<BodyDef>& defs) {
  for (std::size_t i = 0; i < defs.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (defs[i].type == BodyType::fixed && defs[j].type == BodyType::fixed) continue;
      const double depth = box_overlap(defs[i], defs[j]);
      if (depth > kStartOverlapTolerance) {
        throw InputError("the start state is impossible: bodies '" + defs[j].name + "' and '" +
                         defs[i].name + "' overlap by " + std::to_string(depth) +
                         " m at the start; move the start pose (the engines would each push "
                         "them apart differently)");
      }
    }
  }
}

// "(x, y, theta, vx, vy, omega)" for messages
std::string describe_state(const State& s) {
  std::string text = "(";
  for (int i = 0; i < 6; ++i) text += (i > 0 ? ", " : "") + fmt::format("{:g}", s[i]);
  return text + ")";
}

}  // namespace

std::vector<BodyId> check_task_scene(const Task& task, const std::vector<BodyDef>& bodies,
                                     BodyId actuated) {
  const EpisodeSpec& episode = task.episode();
  if (actuated.index >= bodies.size()) {
    throw InputError(
        fmt::format("the task's build() returned body #{} as the actuated one but added {} bodies",
                    actuated.index, bodies.size()));
  }
  const BodyDef& body = bodies[actuated.index];
  if (body.type != BodyType::dynamic) {
    throw InputError("the task's actuated body '" + body.name +
                     "' is fixed: a wrench on it does nothing, so no policy can move it; "
                     "make it BodyType::dynamic");
  }
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (bodies[i].name == bodies[j].name) {
        throw InputError(fmt::format(
            "the task adds two bodies called '{}' (#{} and #{}): body names must be unique in "
            "a world (tracked_bodies(), messages and MuJoCo's model name bodies by them)",
            bodies[i].name, j, i));
      }
    }
  }
  std::vector<BodyId> recorded{actuated};
  for (const std::string& name : task.tracked_bodies()) {
    const auto found = std::find_if(bodies.begin(), bodies.end(),
                                    [&](const BodyDef& d) { return d.name == name; });
    if (found == bodies.end()) {
      throw InputError("the task's tracked_bodies() names '" + name +
                       "', which build() does not add");
    }
    const BodyId id{static_cast<std::uint32_t>(found - bodies.begin())};
    if (found->type != BodyType::dynamic) {
      throw InputError("the task's tracked body '" + name +
                       "' is fixed: its state never changes, so there is nothing to record");
    }
    if (std::find(recorded.begin(), recorded.end(), id) != recorded.end()) {
      throw InputError("the task's tracked_bodies() names '" + name + "' twice" +
                       (id == actuated ? " (the actuated body is always recorded first)" : ""));
    }
    recorded.push_back(id);
  }
  std::vector<State> defined;
  for (BodyId id : recorded) {
    const BodyDef& d = bodies[id.index];
    defined.push_back(make_state(d.pose, d.velocity));
  }
  const State observed = task.observe(defined);
  if ((observed - episode.initial_state).cwiseAbs().maxCoeff() > 1e-12 ||
      !episode.initial_state.allFinite() || !observed.allFinite()) {
    throw InputError("the task's EpisodeSpec::initial_state " +
                     describe_state(episode.initial_state) +
                     " differs from the observation of its bodies as defined " +
                     describe_state(observed) + " (actuated body '" + body.name +
                     "'): rollouts start from the bodies, while policies (the DMP) read "
                     "initial_state; set initial_state to observe() of the bodies' defined "
                     "poses and velocities");
  }
  // start and goal: a state outside the divergence box ends every rollout that meets it
  const auto require_in_bounds = [&](const std::string& what, const State& state, const char* why) {
    if (state_in_bounds(state, episode)) return;
    throw InputError(fmt::format(
        "the task's {} {} lies outside its divergence bounds (position_bound {:g}, angle_bound "
        "{:g}, speed_bound {:g}): {}",
        what, describe_state(state), episode.position_bound, episode.angle_bound,
        episode.speed_bound, why));
  };
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    require_in_bounds("start of body '" + bodies[recorded[i].index].name + "'", defined[i],
                      "every rollout would be flagged diverged at once");
  }
  require_in_bounds("start", episode.initial_state,
                    "every rollout would be flagged diverged at once");
  require_in_bounds("goal", episode.goal, "a rollout that reached it would be flagged diverged");
  check_start_overlaps(bodies);
  return recorded;
}

std::vector<std::string> recorded_body_names(const Task& task) {
  SceneRecorder scene;
  const BodyId actuated = task.build(scene);
  std::vector<std::string> names;
  for (BodyId id : check_task_scene(task, scene.bodies, actuated)) {
    names.push_back(scene.bodies[id.index].name);
  }
  return names;
}

bool state_in_bounds(const State& s, const EpisodeSpec& e) {
  if (!s.allFinite()) return false;
  return std::abs(s[0]) <= e.position_bound && std::abs(s[1]) <= e.position_bound &&
         std::abs(s[2]) <= e.angle_bound && std::abs(s[3]) <= e.speed_bound &&
         std::abs(s[4]) <= e.speed_bound && std::abs(s[5]) <= e.speed_bound;
}

RolloutRunner::RolloutRunner(std::unique_ptr<World> world, const Task& task, int substeps)
    : world_(std::move(world)), task_(task) {
  if (!world_) throw RunError("RolloutRunner needs a world");
  if (substeps < 0) throw RunError("RolloutRunner: substeps must be >= 0");
  substeps_ = substeps > 0 ? substeps : task_.episode().substeps;
  if (task_.episode().physics_steps(substeps_) > EpisodeSpec::kMaxPhysicsSteps) {
    throw InputError("a rollout of " + std::to_string(task_.episode().horizon) +
                     " control steps x " + std::to_string(substeps_) + " substeps is " +
                     std::to_string(task_.episode().physics_steps(substeps_)) +
                     " physics steps, more than the " +
                     std::to_string(EpisodeSpec::kMaxPhysicsSteps) + " allowed");
  }
  if (world_->body_count() != 0) throw RunError("RolloutRunner needs an empty world");
  world_->set_gravity(task_.episode().gravity);
  SceneRecorder scene;  // the scene checked before any engine sees it
  const BodyId actuated = task_.build(scene);
  recorded_ = check_task_scene(task_, scene.bodies, actuated);
  scratch_.resize(recorded_.size());
  mass_ = scene.bodies[actuated.index].mass;
  body_ = task_.build(*world_);
  if (!(body_ == actuated) || world_->body_count() != scene.bodies.size()) {
    throw InputError(
        "the task's build() returned another actuated body or scene on a second call: it "
        "must build the same scene every time");
  }
}

void RolloutRunner::set_disturbances(std::vector<Disturbance> disturbances) {
  for (const Disturbance& d : disturbances) {
    if (!std::isfinite(d.magnitude) || d.magnitude < 0.0 || !std::isfinite(d.direction) ||
        !std::isfinite(d.time) || d.time < 0.0 || !std::isfinite(d.duration) || d.duration < 0.0) {
      throw InputError(
          "a disturbance needs a finite magnitude, time and duration >= 0 and a finite direction");
    }
  }
  disturbances_ = std::move(disturbances);
}

Wrench RolloutRunner::disturbance_at(long long step) const {
  Wrench w{};
  for (const std::size_t i : active_) {
    const Scheduled& d = scheduled_[i];
    if (d.start >= 0 && step >= d.start && step < d.start + d.steps) {
      w.fx += d.force.x;
      w.fy += d.force.y;
    }
  }
  return w;
}

void RolloutRunner::select_active(long long first, long long end) {
  active_.clear();  // capacity reserved in start(): no allocation per step
  for (std::size_t i = 0; i < scheduled_.size(); ++i) {
    const Scheduled& d = scheduled_[i];
    if (d.start >= 0 && d.start < end && d.start + d.steps > first) active_.push_back(i);
  }
}

void RolloutRunner::run(Policy& policy, RandomStream& rng, Trajectory& out,
                        const std::function<void(int)>& at_instant) {
  const int width = policy.record_width();
  start(out, width);
  policy.begin_episode(task_.episode());
  if (at_instant) at_instant(0);
  for (int t = 0; t < task_.episode().horizon; ++t) {
    const bool going_on = advance(
        policy.act(t, out.states[static_cast<std::size_t>(t)], rng, out.record_slot(t)), out);
    if (at_instant) at_instant(t + 1);
    if (!going_on) break;
  }
}

void RolloutRunner::start(Trajectory& out, int record_width) {
  const EpisodeSpec& ep = task_.episode();
  const auto horizon = static_cast<std::size_t>(ep.horizon);
  // size once; a second run of the same shape reuses every buffer
  const auto recorded = static_cast<std::size_t>(recorded_.size());
  out.states.resize(horizon + 1);
  out.bodies.resize((horizon + 1) * recorded);
  out.body_count = static_cast<int>(recorded);
  out.actions.resize(horizon);
  out.contacts.resize(horizon);
  out.records.resize(horizon * static_cast<std::size_t>(std::max(record_width, 0)));
  out.record_width = record_width;
  out.steps = 0;
  out.diverged = false;
  out.diverged_at = -1;

  world_->reset();
  const double dt = physics_dt();
  // the disturbances' physics steps: an impulse is one step of m dv / dt; a pulse lasts
  // tau rounded to whole steps; a triggered one is placed when the first contact is seen
  scheduled_.clear();
  for (const Disturbance& d : disturbances_) {
    Scheduled sd;
    const double f = d.kind == DisturbanceKind::impulse ? mass_ * d.magnitude / dt : d.magnitude;
    sd.force = Vec2{f * std::cos(d.direction), f * std::sin(d.direction)};
    sd.steps = d.kind == DisturbanceKind::impulse ? 1 : std::max(1LL, steps_of(d.duration));
    sd.start = d.at_first_contact ? -1 : steps_of(d.time);
    scheduled_.push_back(sd);
  }
  active_.reserve(scheduled_.size());
  waiting_for_contact_ = std::any_of(disturbances_.begin(), disturbances_.end(),
                                     [](const Disturbance& d) { return d.at_first_contact; });
  observe(0, out);
  ended_ = false;
}

long long RolloutRunner::steps_of(double seconds) const {
  return std::llround(seconds / physics_dt());
}

bool RolloutRunner::observe(std::size_t t, Trajectory& out) {
  const EpisodeSpec& ep = task_.episode();
  const std::size_t recorded = recorded_.size();
  bool in_bounds = true;
  for (std::size_t i = 0; i < recorded; ++i) {
    const BodyId id = recorded_[i];
    scratch_[i] = make_state(world_->pose(id), world_->velocity(id));
    out.bodies[t * recorded + i] = scratch_[i];
    in_bounds = in_bounds && state_in_bounds(scratch_[i], ep);
  }
  out.states[t] = task_.observe(scratch_);
  return in_bounds && state_in_bounds(out.states[t], ep);
}

bool RolloutRunner::advance(const Action& a, Trajectory& out) {
  const EpisodeSpec& ep = task_.episode();
  if (ended_ || out.steps >= ep.horizon || out.diverged) {
    throw RunError("RolloutRunner::advance: the episode has ended; start() another");
  }
  const int t = out.steps;
  const auto ti = static_cast<std::size_t>(t);
  const double dt = physics_dt();
  out.actions[ti] = a;
  const Wrench w{a[0], a[1], a[2]};
  if (scheduled_.empty()) {
    for (int k = 0; k < substeps_; ++k) {
      world_->apply_wrench(body_, w);  // a wrench lasts one physics step
      world_->step(dt);
    }
  } else {
    // only the disturbances that act within this control step are looked at per physics
    // step (execution noise schedules one per control step)
    const long long first = static_cast<long long>(t) * substeps_;
    select_active(first, first + substeps_);
    for (int k = 0; k < substeps_; ++k) {
      const Wrench push = disturbance_at(first + k);
      world_->apply_wrench(body_, Wrench{w.fx + push.fx, w.fy + push.fy, w.torque});
      world_->step(dt);
      // the trigger, seen at physics-step resolution (an impact can end within one
      // control step): from the next physics step on, plus each delay
      if (waiting_for_contact_ && world_->contact_summary().count > 0) {
        waiting_for_contact_ = false;
        for (std::size_t i = 0; i < disturbances_.size(); ++i) {
          if (disturbances_[i].at_first_contact) {
            scheduled_[i].start = first + k + 1 + steps_of(disturbances_[i].time);
          }
        }
        select_active(first, first + substeps_);
      }
    }
  }
  const bool in_bounds = observe(ti + 1, out);
  out.contacts[ti] = world_->contact_summary();
  out.steps = t + 1;
  if (!a.allFinite() || !in_bounds) {
    out.diverged = true;
    out.diverged_at = t;
    ended_ = true;
    return false;
  }
  ended_ = out.steps == ep.horizon;
  return !ended_;
}

double squared_distance_cost(const Trajectory& trajectory, const State& goal) {
  double cost = 0.0;
  for (int t = 0; t <= trajectory.steps; ++t) {
    cost += (trajectory.states[static_cast<std::size_t>(t)] - goal).squaredNorm();
  }
  return cost;
}

}  // namespace peglab
