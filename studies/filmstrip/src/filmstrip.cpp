#include "peglab/studies/filmstrip.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "peglab/core/errors.hpp"
#include "peglab/core/scene_recorder.hpp"
#include "peglab/experiments/player.hpp"
#include "peglab/studies/learning.hpp"

namespace peglab {
namespace {

// Fig. 1 draws one moving body (the actuated one) among the fixed ones
bool one_moving_body(const LearningGroup& g) { return g.base.task->tracked_bodies().empty(); }

// Half the longest side of the actuated body: its reach when it turns
double actuated_half_length(const Task& task) {
  SceneRecorder recorder;
  const BodyId id = task.build(recorder);
  const BoxShape& shape = recorder.bodies[id.index].shape;
  return std::max(shape.half_width, shape.half_height);
}

// Control steps at equal fractions of the distance the body travels (its centre path plus
// half its length times the angle turned), so the frames show the motion, not the rest
std::vector<int> frame_steps(const Trajectory& tr, double half_length, int frames) {
  std::vector<double> travelled(static_cast<std::size_t>(tr.steps) + 1, 0.0);
  for (int t = 1; t <= tr.steps; ++t) {
    const State d = tr.body(t, 0) - tr.body(t - 1, 0);
    travelled[static_cast<std::size_t>(t)] = travelled[static_cast<std::size_t>(t - 1)] +
                                             std::hypot(d[0], d[1]) + half_length * std::abs(d[2]);
  }
  const double total = travelled.back();
  std::vector<int> steps;
  for (int f = 0; f < frames; ++f) {
    int step = tr.steps;
    if (f < frames - 1 && total > 0.0) {
      const double target = total * f / (frames - 1);
      step = static_cast<int>(std::lower_bound(travelled.begin(), travelled.end(), target) -
                              travelled.begin());
    }
    if (steps.empty() || step > steps.back()) steps.push_back(step);
  }
  return steps;
}

}  // namespace

FilmstripStudy::FilmstripStudy(const SuiteContext& context, const LearningGroup& group)
    : context_(context), group_(group) {
  const ExperimentFile& file = context.file();
  if (auto frames = file.integer("filmstrip", "frames")) {
    if (*frames < 2 || *frames > 100) {
      throw InputError(file.where("filmstrip", "frames") + "'frames' must be in [2, 100]");
    }
    frames_ = static_cast<int>(*frames);
  }
  learners_ = file.strings("filmstrip", "learners").value_or(group.learners);
  for (const std::string& l : learners_) {
    if (std::find(group.learners.begin(), group.learners.end(), l) == group.learners.end()) {
      throw InputError(file.where("filmstrip", "learners") + "learner '" + l +
                       "' is not one of [learning." + group.name + "]'s");
    }
  }
  require_unique(file, "filmstrip", "learners", learners_);
}

std::string FilmstripStudy::actuated_name() const {
  SceneRecorder recorder;
  const BodyId id = group_.base.task->build(recorder);
  return recorder.bodies[id.index].name;
}

std::vector<TableSpec> FilmstripStudy::tables() const {
  return {{"filmstrip",
           {{"backend", ColumnType::text},
            {"learner", ColumnType::text},
            {"seed", ColumnType::integer},
            {"step", ColumnType::integer},
            {"x", ColumnType::real},
            {"y", ColumnType::real},
            {"theta", ColumnType::real},
            {"diverged", ColumnType::integer}},
           {"backend", "step"}}};
}

FilmstripStudy::Shown FilmstripStudy::shown_run(const ResultStore& store,
                                                const std::string& backend) const {
  const auto found = store.query(fmt::format(
      "SELECT learner, seed, theta FROM learning_runs WHERE grp = '{}' AND backend = '{}' AND "
      "learned = 1 ORDER BY learner, seed",
      group_.name, backend));
  const auto rank = [&](const std::string& learner) {
    return std::find(learners_.begin(), learners_.end(), learner) - learners_.begin();
  };
  const std::vector<std::string>* best = nullptr;
  for (const auto& row : found) {
    if (best == nullptr || rank(row[0]) < rank((*best)[0])) best = &row;
  }
  if (best == nullptr) return {};
  return {(*best)[0], std::stoull((*best)[1]), split_theta((*best)[2])};
}

Unit FilmstripStudy::filmstrip_unit(const std::string& backend, const ResultStore& store) const {
  Unit u;
  u.key = "filmstrip/" + backend;
  u.kind = "filmstrip";
  u.expected_cost = episode_cost(*group_.base.task);
  const Shown shown = shown_run(store, backend);
  const LearningProblem problem =
      with_learner(group_.base, *group_.experiment,
                   shown.learner.empty() ? group_.learners.front() : shown.learner);
  u.run = [this, problem, shown, backend]() -> std::vector<StoreRows> {
    StoreRows rows("filmstrip");
    if (shown.learner.empty()) return {rows};  // nothing learned on this engine
    ProblemRollouts rollouts(problem, &context_.catalog().backends.at(backend));
    rollouts.run(shown.theta, StreamKey{shown.seed}, true);
    const Trajectory& tr = rollouts.trajectory();
    for (const int step : frame_steps(tr, actuated_half_length(*problem.task), frames_)) {
      const State& s = tr.body(step, 0);  // the actuated body, the one Fig. 1 moves
      rows.add({{"backend", backend},
                {"learner", shown.learner},
                {"seed", static_cast<long long>(shown.seed)},
                {"step", static_cast<long long>(step)},
                {"x", s[0]},
                {"y", s[1]},
                {"theta", s[2]},
                {"diverged", static_cast<long long>(tr.diverged)}});
    }
    return {rows};
  };
  return u;
}

long FilmstripStudy::dependent_count() const {
  return static_cast<long>(context_.backends().size());
}

std::vector<Unit> FilmstripStudy::plan_dependent(const ResultStore& store) const {
  std::vector<Unit> units;
  for (const std::string& backend : context_.backends()) {
    units.push_back(filmstrip_unit(backend, store));
  }
  return units;
}

StudyEntry FilmstripStudy::entry() {
  StudyEntry e;
  e.name = "filmstrip";
  e.description =
      "[filmstrip]: a learning group's learned policy replayed on each engine, drawn at frames "
      "(Fig. 1), and a rollout player of it";
  e.keys = {text_param("group", "", {}, "default: the first group whose task tracks no body"),
            integer_param("frames", 8, 2, 100, "poses drawn per engine"),
            texts_param("learners", {}, {}, 0, 100,
                        "whose learned run is shown, in order (default: the group's learners)")};
  e.order = 50;
  e.figures_module = "filmstrip_figures.py";
  e.figures_dir = builtin_figures_dir(PEGLAB_STUDY_SOURCE_DIR);
  e.load = [](SuiteContext& context) -> std::unique_ptr<Study> {
    const ExperimentFile& file = context.file();
    file.require_leaf("filmstrip");
    file.require_keys_in("filmstrip", {"group", "frames", "learners"});
    const LearningStudy* learning = context.find<LearningStudy>("learning");
    const std::vector<LearningGroup> none;
    const std::vector<LearningGroup>& groups = learning ? learning->groups() : none;
    const auto drawable = std::find_if(groups.begin(), groups.end(), one_moving_body);
    const auto named = file.string("filmstrip", "group");
    if (!named) {
      return drawable == groups.end() ? nullptr
                                      : std::make_unique<FilmstripStudy>(context, *drawable);
    }
    const LearningGroup* g = learning ? learning->group(*named) : nullptr;
    if (g == nullptr) {
      throw InputError(file.where("filmstrip", "group") + "no [learning." + *named +
                       "] in this suite");
    }
    if (!one_moving_body(*g)) {
      throw InputError(file.where("filmstrip", "group") + "[learning." + g->name + "]'s task '" +
                       g->base.task_name +
                       "' tracks bodies besides the actuated one; the filmstrip draws one "
                       "moving body: name another group");
    }
    return std::make_unique<FilmstripStudy>(context, *g);
  };
  return e;
}

}  // namespace peglab
