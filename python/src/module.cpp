// peglab's Python door (issue 14): the catalog, a planar world on any backend, episodes
// and batches as numpy arrays, the learners' ask/tell, and a step-by-step episode for the
// Gymnasium environment (peglab/gym.py). Everything goes through the same C++ the CLI
// runs, so a rollout here is bit-identical to `peglab rollout`'s CSV.
//
// Errors: InputError becomes ValueError and RunError RuntimeError, with the CLI's message;
// a wrong argument type is pybind11's TypeError. Long calls release the GIL.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "peglab/builtin/catalog.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/core/rollout.hpp"
#include "peglab/core/scene_recorder.hpp"
#include "peglab/core/version.hpp"
#include "peglab/experiments/experiment_file.hpp"
#include "peglab/experiments/learning.hpp"
#include "peglab/experiments/plugins.hpp"
#include "peglab/experiments/settings.hpp"
#include "peglab/plugin/loader.hpp"

namespace py = pybind11;

namespace peglab::python {
namespace {

// One catalog per process, as in the CLI: built-ins, then PEGLAB_PLUGIN_PATH at import.
// Plugins only add entries; entries are never removed, so references into it stay valid.
Catalog& catalog() {
  static Catalog instance = [] {
    Catalog c = builtin_catalog();
    if (const char* path = std::getenv("PEGLAB_PLUGIN_PATH")) load_plugin_path(c, path);
    return c;
  }();
  return instance;
}

py::list describe_params(const std::vector<ParamSpec>& specs) {
  py::list out;
  for (const ParamSpec& p : specs) {
    py::dict d;
    d["name"] = p.name;
    d["kind"] = p.kind == ParamKind::real      ? "real"
                : p.kind == ParamKind::integer ? "integer"
                                               : "boolean";
    d["default"] = p.default_value;
    d["min"] = p.min;
    d["max"] = p.max;
    d["help"] = p.doc;
    out.append(d);
  }
  return out;
}

template <typename Entry>
py::list describe(const Registry<Entry>& registry,
                  const std::function<void(const Entry&, py::dict&)>& extra = {}) {
  py::list out;
  for (const Entry& e : registry.entries()) {
    py::dict d;
    d["name"] = e.name;
    d["description"] = e.description;
    d["origin"] = registry.origin(e.name);
    if (extra) extra(e, d);
    out.append(d);
  }
  return out;
}

// "key=value" strings from a {key: value} dict, in the dict's order
std::vector<std::string> assignments(const py::dict& sets) {
  std::vector<std::string> out;
  for (const auto& [key, value] : sets) {
    out.push_back(py::str(key).cast<std::string>() + "=" + py::str(value).cast<std::string>());
  }
  return out;
}

// --- a planar world ------------------------------------------------------------------

// A number that enters the engine from Python: NaN or inf would silently poison the pose
// (rollouts and batches already refuse them)
double finite(double v, const char* what) {
  if (!std::isfinite(v)) throw InputError(std::string(what) + " must be a finite number");
  return v;
}

// A seed or an iteration as peglab's CLI takes it: an integer in [0, 2^64 - 1] (pybind's
// own conversion refuses -1 with "incompatible function arguments", which names no rule)
std::uint64_t unsigned_value(const py::int_& value, const char* what) {
  const auto refuse = [&] {
    return InputError(std::string(what) + " must be an integer in [0, 2^64 - 1], got " +
                      py::str(py::handle(value)).cast<std::string>());
  };
  if (PyObject_RichCompareBool(value.ptr(), py::int_(0).ptr(), Py_LT) == 1) throw refuse();
  const unsigned long long v = PyLong_AsUnsignedLongLong(value.ptr());
  if (PyErr_Occurred() != nullptr) {
    PyErr_Clear();
    throw refuse();
  }
  return v;
}
std::uint64_t seed_value(const py::int_& seed) { return unsigned_value(seed, "seed"); }

// The CLI's largest batch (the learners' batch_size bound): a batch beyond it is refused
// rather than run for minutes with no way to stop it
constexpr Eigen::Index kMaxBatchRows = 10000;

class PyWorld {
 public:
  PyWorld(const std::string& backend, const py::dict& settings) {
    const BackendEntry& entry = catalog().backends.at(backend);
    ParamSet values = entry.default_settings();
    for (const auto& [key, value] : settings) {
      values.set_from_string(py::str(key).cast<std::string>(), py::str(value).cast<std::string>());
    }
    world_ = entry.create(values);
  }
  std::uint32_t add_body(const std::string& name, double half_width, double half_height, double x,
                         double y, double theta, double vx, double vy, double omega, bool fixed,
                         double mass, double friction, double restitution) {
    BodyDef d;
    d.name = name;
    d.shape = BoxShape{half_width, half_height};
    d.pose = Pose{x, y, theta};
    d.velocity = Twist{vx, vy, omega};
    d.type = fixed ? BodyType::fixed : BodyType::dynamic;
    d.mass = mass;
    d.friction = friction;
    d.restitution = restitution;
    validate_body_def(d);
    return world_->add_body(d).index;
  }
  BodyId body(std::uint32_t index) const {
    if (index >= world_->body_count()) {
      throw InputError("no body " + std::to_string(index) + " in this world (it has " +
                       std::to_string(world_->body_count()) + ")");
    }
    return BodyId{index};
  }
  World& world() { return *world_; }

 private:
  std::unique_ptr<World> world_;
};

// --- episodes as numpy arrays ----------------------------------------------------------

py::array_t<double> matrix(const double* data, py::ssize_t rows, py::ssize_t cols) {
  py::array_t<double> a({rows, cols});
  std::copy(data, data + rows * cols, a.mutable_data());
  return a;
}

py::dict trajectory_dict(const Trajectory& tr, const Task& task,
                         const std::vector<std::string>& body_names) {
  const py::ssize_t steps = tr.steps;
  py::dict d;
  d["states"] = matrix(tr.states.data()->data(), steps + 1, 6);
  py::array_t<double> bodies({steps + 1, static_cast<py::ssize_t>(tr.body_count), py::ssize_t{6}});
  std::copy(tr.bodies.data()->data(), tr.bodies.data()->data() + (steps + 1) * tr.body_count * 6,
            bodies.mutable_data());
  d["bodies"] = bodies;
  d["body_names"] = body_names;
  d["actions"] = matrix(steps > 0 ? tr.actions.data()->data() : nullptr, steps, 3);
  d["records"] = matrix(tr.records.data(), steps, tr.record_width);
  py::array_t<int> contacts(steps);
  py::array_t<double> penetration(steps);
  for (py::ssize_t t = 0; t < steps; ++t) {
    contacts.mutable_at(t) = tr.contacts[static_cast<std::size_t>(t)].count;
    penetration.mutable_at(t) = tr.contacts[static_cast<std::size_t>(t)].max_penetration;
  }
  d["contacts"] = contacts;
  d["max_penetration"] = penetration;
  d["steps"] = tr.steps;
  d["diverged"] = tr.diverged;
  d["diverged_at"] = tr.diverged_at;
  d["success"] = !tr.diverged && task.success(tr);
  d["cost"] = reported_cost(task, tr);
  return d;
}

// peglab rollout's episode: the same parameters, settings, world, policy and stream
py::dict rollout(const std::string& task_name, const std::string& backend_name,
                 const std::string& policy_name, const py::int_& seed_arg, const py::dict& sets) {
  const std::uint64_t seed = seed_value(seed_arg);
  // the setup `peglab rollout` makes (the same lookups, defaults and assignments)
  EpisodeSetup setup =
      resolve_episode_setup(catalog().tasks, catalog().policies, catalog().backends, task_name,
                            policy_name, {backend_name}, assignments(sets), "run on");
  const TaskEntry& task_entry = *setup.task;
  const BackendEntry& backend_entry = *setup.backends.front();
  const PolicyEntry& policy_entry = *setup.policy;
  const RunParams& params = setup.params;
  const std::unique_ptr<Task> task = task_entry.make(params.task);
  Trajectory tr;
  std::vector<std::string> names;
  {
    py::gil_scoped_release free;
    RolloutRunner runner(backend_entry.create(params.backend(backend_entry.name)), *task);
    const std::unique_ptr<Policy> policy = policy_entry.make(params.policy);
    RandomStream rng(StreamKey{seed, 0, 0, 0});
    runner.run(*policy, rng, tr);
    names = recorded_body_names(*task);
  }
  return trajectory_dict(tr, *task, names);
}

// --- a learning problem from an experiment file ------------------------------------------

class PyBatch {
 public:
  std::vector<RolloutSample> samples;
  std::vector<char> success;
  std::vector<Trajectory> trajectories;  // kept when asked for (evaluate(trajectories=True))
  double seconds = 0.0;  // wall time of the C++ batch alone (docs/benchmarks.md "Python")
};

class PyProblem {
 public:
  PyProblem(const std::string& path, std::optional<std::string> backend,
            std::optional<std::string> learner, std::optional<py::int_> seed_arg,
            const py::dict& sets, int jobs) {
    std::optional<std::uint64_t> seed;
    if (seed_arg) seed = seed_value(*seed_arg);
    const std::vector<std::string> file_sets = assignments(sets);
    load_experiment_plugins(catalog(), path, file_sets);
    ExperimentFile file = ExperimentFile::load(path);
    apply_experiment_sets(file, catalog(), file_sets);
    problem_ = load_learning_problem(catalog(), file, LearningOverrides{backend, learner, seed});
    if (jobs < 0) throw InputError("jobs must be >= 0 (0: every core)");
    jobs_ = jobs == 0 ? tbb::this_task_arena::max_concurrency() : jobs;
  }
  const LearningProblem& problem() const { return problem_; }
  int parameter_count() const { return static_cast<int>(problem_.initial.size()); }

  // K rollouts, parameters from the rows of thetas, rollout k with stream (seed, run,
  // iteration, k) as in run_learning: the same batch as `peglab learn`'s at that iteration
  PyBatch run_batch(const Eigen::MatrixXd& thetas, const py::int_& iteration_arg, bool noise_free,
                    bool keep_trajectories = false) {
    const std::uint64_t iteration = unsigned_value(iteration_arg, "iteration");
    if (thetas.rows() > kMaxBatchRows) {
      throw InputError("a batch holds at most " + std::to_string(kMaxBatchRows) +
                       " rows (the learners' largest batch_size), got " +
                       std::to_string(thetas.rows()) + ": split it");
    }
    if (thetas.cols() != parameter_count()) {
      throw InputError("expected parameter vectors of " + std::to_string(parameter_count()) +
                       " numbers (rows), got " + std::to_string(thetas.cols()));
    }
    PyBatch batch;
    const auto k_count = static_cast<std::size_t>(thetas.rows());
    batch.samples.resize(k_count);
    batch.success.resize(k_count);
    if (keep_trajectories) batch.trajectories.resize(k_count);
    py::gil_scoped_release free;
    const auto started = std::chrono::steady_clock::now();
    tbb::task_arena arena(jobs_);
    tbb::enumerable_thread_specific<std::unique_ptr<ProblemRollouts>> workers;
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, k_count, [&](std::size_t k) {
        std::unique_ptr<ProblemRollouts>& w = workers.local();
        if (!w) w = std::make_unique<ProblemRollouts>(problem_);
        const Eigen::VectorXd theta = thetas.row(static_cast<Eigen::Index>(k)).transpose();
        batch.samples[k] =
            w->run(theta, StreamKey{problem_.seed, problem_.run, iteration, k}, noise_free);
        batch.success[k] = w->succeeded() ? 1 : 0;
        if (keep_trajectories) batch.trajectories[k] = w->trajectory();
      });
    });
    batch.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return batch;
  }

 private:
  LearningProblem problem_;
  int jobs_ = 1;
};

py::dict batch_dict(const PyBatch& b) {
  const auto n = static_cast<py::ssize_t>(b.samples.size());
  py::array_t<double> cost(n);
  py::array_t<bool> diverged(n), success(n);
  for (py::ssize_t k = 0; k < n; ++k) {
    const RolloutSample& s = b.samples[static_cast<std::size_t>(k)];
    // a diverged rollout's cost is a partial sum: never let it look good
    cost.mutable_at(k) = s.diverged ? std::numeric_limits<double>::infinity() : s.cost;
    diverged.mutable_at(k) = s.diverged;
    success.mutable_at(k) = b.success[static_cast<std::size_t>(k)] != 0;
  }
  py::dict d;
  d["cost"] = cost;
  d["diverged"] = diverged;
  d["success"] = success;
  d["seconds"] = b.seconds;
  if (!b.trajectories.empty()) {
    // (K, T + 1, 6) observations and (K, T, 3) actions; NaN after a rollout's last step
    // (a diverged one stops early), steps (K,) says how many are real
    const Trajectory& first = b.trajectories.front();
    const auto horizon = static_cast<py::ssize_t>(first.actions.size());
    py::array_t<double> states({n, horizon + 1, py::ssize_t{6}});
    py::array_t<double> actions({n, horizon, py::ssize_t{3}});
    py::array_t<int> steps(n);
    std::fill(states.mutable_data(), states.mutable_data() + states.size(), std::nan(""));
    std::fill(actions.mutable_data(), actions.mutable_data() + actions.size(), std::nan(""));
    for (py::ssize_t k = 0; k < n; ++k) {
      const Trajectory& tr = b.trajectories[static_cast<std::size_t>(k)];
      steps.mutable_at(k) = tr.steps;
      std::copy(tr.states.data()->data(), tr.states.data()->data() + (tr.steps + 1) * 6,
                states.mutable_data(k));
      if (tr.steps > 0) {
        std::copy(tr.actions.data()->data(), tr.actions.data()->data() + tr.steps * 3,
                  actions.mutable_data(k));
      }
    }
    d["states"] = states;
    d["actions"] = actions;
    d["steps"] = steps;
  }
  return d;
}

class PyLearner {
 public:
  PyLearner(const PyProblem& problem, std::optional<std::string> name) {
    const LearningProblem& p = problem.problem();
    const LearnerEntry& entry = name ? catalog().learners.at(*name) : p.learner;
    ParamSet params = name && *name != p.learner_name ? entry.default_params() : p.learner_params;
    learner_ = entry.make(params, learner_setup(p, learner_stream_key(p.seed, p.run)));
  }
  Eigen::MatrixXd ask() {
    const std::vector<Eigen::VectorXd> thetas = learner_->ask();
    last_ask_ = static_cast<Eigen::Index>(thetas.size());
    Eigen::MatrixXd out(last_ask_, learner_->parameters().size());
    for (Eigen::Index k = 0; k < last_ask_; ++k) out.row(k) = thetas[static_cast<std::size_t>(k)];
    return out;
  }
  py::dict tell(const PyBatch& batch) {
    const UpdateInfo info = learner_->tell(batch.samples);
    py::dict d;
    d["updated"] = info.updated;
    d["used"] = info.used;
    d["excluded"] = info.excluded;
    d["mean_cost"] = info.mean_cost;
    return d;
  }
  Eigen::VectorXd parameters() const { return learner_->parameters(); }
  int iteration() const { return learner_->iteration(); }
  std::string name() const { return std::string(learner_->name()); }

 private:
  std::unique_ptr<Learner> learner_;
  Eigen::Index last_ask_ = 0;
};

// --- one episode, step by step (the gym environment's engine) --------------------------

class PyEpisode {
 public:
  PyEpisode(const std::string& task_name, const std::string& backend_name, const py::dict& sets) {
    const TaskEntry& task_entry = catalog().tasks.at(task_name);
    const BackendEntry& backend_entry = catalog().backends.at(backend_name);
    RunParams params{task_entry.default_params(),
                     ParamSet("policy", {}),
                     {{backend_entry.name, backend_entry.default_settings()}}};
    apply_settings(params, assignments(sets));
    task_ = task_entry.make(params.task);
    runner_ = std::make_unique<RolloutRunner>(
        backend_entry.create(params.backend(backend_entry.name)), *task_);
    names_ = recorded_body_names(*task_);
  }
  State reset() {
    runner_->start(trajectory_);
    started_ = true;
    return trajectory_.states[0];
  }
  // (observation, step cost, diverged, ended)
  py::tuple step(const Action& action) {
    require_started("step");
    if (!action.allFinite()) throw InputError("an action must hold finite numbers");
    bool going_on = false;
    {
      py::gil_scoped_release free;
      going_on = runner_->advance(action, trajectory_);
    }
    const int t = trajectory_.steps;
    const State& s = trajectory_.states[static_cast<std::size_t>(t)];
    double cost = 0.0;
    if (const std::optional<double> q = task_->state_cost(trajectory_, t)) {
      cost = *q;
    } else {
      cost = (s - task_->episode().goal).squaredNorm();  // eq. 2-3's term at this step
    }
    return py::make_tuple(s, cost, trajectory_.diverged, !going_on);
  }
  bool success() const {
    require_started("success");
    return !trajectory_.diverged && task_->success(trajectory_);
  }
  const EpisodeSpec& spec() const { return task_->episode(); }
  int steps() const { return started_ ? trajectory_.steps : 0; }
  py::dict trajectory() const {
    require_started("trajectory");
    return trajectory_dict(trajectory_, *task_, names_);
  }
  py::list scene() const {
    SceneRecorder scene;
    task_->build(scene);
    py::list out;
    for (const BodyDef& b : scene.bodies) {
      py::dict d;
      d["name"] = b.name;
      d["half_width"] = b.shape.half_width;
      d["half_height"] = b.shape.half_height;
      d["x"] = b.pose.x;
      d["y"] = b.pose.y;
      d["theta"] = b.pose.theta;
      d["fixed"] = b.type == BodyType::fixed;
      out.append(d);
    }
    return out;
  }
  const std::vector<std::string>& recorded_names() const { return names_; }

 private:
  // before the first start() the trajectory is empty: reading it crashed (issue 28)
  void require_started(const char* what) const {
    if (!started_)
      throw RunError(std::string(what) + "(): the episode has not started: call reset() first");
  }
  std::unique_ptr<Task> task_;
  std::unique_ptr<RolloutRunner> runner_;
  Trajectory trajectory_;
  std::vector<std::string> names_;
  bool started_ = false;
};

}  // namespace
}  // namespace peglab::python

PYBIND11_MODULE(_peglab, m) {
  using namespace peglab;
  using namespace peglab::python;
  m.doc() = "peglab: planar contact tasks, policies and learners on Box2D, Bullet and MuJoCo";
  m.attr("__version__") = PEGLAB_VERSION_STRING;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const RunError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  m.def(
      "load_plugin",
      [](const std::string& path) {
        const PluginRecord& r = load_plugin(catalog(), path, "peglab.load_plugin");
        return py::make_tuple(r.path, r.sha256);
      },
      py::arg("path"), "Loads a plugin (as --plugin); returns (canonical path, SHA-256).");
  m.def("tasks", [] {
    return describe<TaskEntry>(catalog().tasks, [](const TaskEntry& e, py::dict& d) {
      d["params"] = describe_params(e.params);
    });
  });
  m.def("policies", [] {
    return describe<PolicyEntry>(catalog().policies, [](const PolicyEntry& e, py::dict& d) {
      d["params"] = describe_params(e.params);
    });
  });
  m.def("learners", [] {
    return describe<LearnerEntry>(catalog().learners, [](const LearnerEntry& e, py::dict& d) {
      d["params"] = describe_params(e.params);
    });
  });
  m.def("backends", [] {
    return describe<BackendEntry>(catalog().backends, [](const BackendEntry& e, py::dict& d) {
      d["built"] = e.built;
      d["params"] = describe_params(e.settings);
    });
  });

  py::class_<PyWorld>(m, "World", "A planar world on one backend (peglab::World).")
      .def(py::init<const std::string&, const py::dict&>(), py::arg("backend"),
           py::arg("settings") = py::dict())
      .def("add_body", &PyWorld::add_body, py::arg("name"), py::arg("half_width"),
           py::arg("half_height"), py::arg("x") = 0.0, py::arg("y") = 0.0, py::arg("theta") = 0.0,
           py::arg("vx") = 0.0, py::arg("vy") = 0.0, py::arg("omega") = 0.0,
           py::arg("fixed") = false, py::arg("mass") = 1.0, py::arg("friction") = 0.3,
           py::arg("restitution") = 0.0)
      .def("set_gravity",
           [](PyWorld& w, double gx, double gy) {
             w.world().set_gravity(Vec2{finite(gx, "gx"), finite(gy, "gy")});
           })
      .def(
          "apply_wrench",
          [](PyWorld& w, std::uint32_t body, double fx, double fy, double torque) {
            w.world().apply_wrench(
                w.body(body), Wrench{finite(fx, "fx"), finite(fy, "fy"), finite(torque, "torque")});
          },
          py::arg("body"), py::arg("fx"), py::arg("fy"), py::arg("torque") = 0.0)
      .def(
          "step",
          [](PyWorld& w, double dt, int count) {
            if (!(dt > 0.0) || count < 1) throw InputError("step needs dt > 0 and count >= 1");
            py::gil_scoped_release free;
            for (int k = 0; k < count; ++k) w.world().step(dt);
          },
          py::arg("dt"), py::arg("count") = 1)
      .def("pose",
           [](PyWorld& w, std::uint32_t body) {
             const Pose p = w.world().pose(w.body(body));
             return py::make_tuple(p.x, p.y, p.theta);
           })
      .def("velocity",
           [](PyWorld& w, std::uint32_t body) {
             const Twist v = w.world().velocity(w.body(body));
             return py::make_tuple(v.vx, v.vy, v.omega);
           })
      .def(
          "contacts",
          [](PyWorld& w) {
            std::vector<ContactPoint> points;
            w.world().contacts(points);
            py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{8}});
            for (std::size_t i = 0; i < points.size(); ++i) {
              const ContactPoint& c = points[i];
              const double row[8] = {static_cast<double>(c.body_a.index),
                                     static_cast<double>(c.body_b.index),
                                     c.point.x,
                                     c.point.y,
                                     c.normal.x,
                                     c.normal.y,
                                     c.normal_impulse,
                                     c.penetration};
              std::copy(row, row + 8, out.mutable_data(static_cast<py::ssize_t>(i)));
            }
            return out;
          },
          "Rows (body_a, body_b, x, y, normal_x, normal_y, normal_impulse, penetration).")
      .def("reset", [](PyWorld& w) { w.world().reset(); })
      .def_property_readonly("body_count", [](PyWorld& w) { return w.world().body_count(); });

  m.def("rollout", &rollout, py::arg("task"), py::arg("backend") = "box2d",
        py::arg("policy") = "pd", py::arg("seed") = 0, py::arg("sets") = py::dict(),
        "One episode, as `peglab rollout`: a dict of numpy arrays (states (T+1, 6), bodies "
        "(T+1, B, 6), actions (T, 3), records, contacts, max_penetration) and steps, "
        "diverged, diverged_at, success, cost.");

  py::class_<PyBatch>(m, "Batch", "The samples of one batch, for Learner.tell.")
      .def_property_readonly("results", &batch_dict)
      .def("__len__", [](const PyBatch& b) { return b.samples.size(); });

  py::class_<PyProblem>(m, "Problem", "A learning problem from an experiment file.")
      .def(py::init<const std::string&, std::optional<std::string>, std::optional<std::string>,
                    std::optional<py::int_>, const py::dict&, int>(),
           py::arg("path"), py::arg("backend") = py::none(), py::arg("learner") = py::none(),
           py::arg("seed") = py::none(), py::arg("sets") = py::dict(), py::arg("jobs") = 0)
      .def_property_readonly("parameter_count", &PyProblem::parameter_count)
      .def_property_readonly("initial", [](const PyProblem& p) { return p.problem().initial; })
      .def_property_readonly("seed", [](const PyProblem& p) { return p.problem().seed; })
      .def_property_readonly("task", [](const PyProblem& p) { return p.problem().task_name; })
      .def_property_readonly("backend", [](const PyProblem& p) { return p.problem().backend_name; })
      .def_property_readonly("learner", [](const PyProblem& p) { return p.problem().learner_name; })
      .def("run_batch", &PyProblem::run_batch, py::arg("thetas"), py::arg("iteration") = 1,
           py::arg("noise_free") = false, py::arg("trajectories") = false)
      .def(
          "evaluate",
          [](PyProblem& p, const Eigen::MatrixXd& thetas, std::uint64_t iteration, bool noise_free,
             bool trajectories) {
            return batch_dict(p.run_batch(thetas, iteration, noise_free, trajectories));
          },
          py::arg("thetas"), py::arg("iteration") = 1, py::arg("noise_free") = true,
          py::arg("trajectories") = false,
          "Costs, success and divergence of each row of thetas (in parallel, GIL released); "
          "with trajectories=True also states (K, T+1, 6), actions (K, T, 3) and steps (K,).")
      .def(
          "make_learner",
          [](const PyProblem& p, std::optional<std::string> name) { return PyLearner(p, name); },
          py::arg("name") = py::none());

  py::class_<PyLearner>(m, "Learner", "A peglab learner's ask/tell.")
      .def("ask", &PyLearner::ask)
      .def("tell", &PyLearner::tell, py::arg("batch"))
      .def_property_readonly("parameters", &PyLearner::parameters)
      .def_property_readonly("iteration", &PyLearner::iteration)
      .def_property_readonly("name", &PyLearner::name);

  py::class_<PyEpisode>(m, "Episode", "One episode of a task, advanced action by action.")
      .def(py::init<const std::string&, const std::string&, const py::dict&>(), py::arg("task"),
           py::arg("backend") = "box2d", py::arg("sets") = py::dict())
      .def("reset", &PyEpisode::reset)
      .def("step", &PyEpisode::step, py::arg("action"))
      .def("success", &PyEpisode::success)
      .def("trajectory", &PyEpisode::trajectory)
      .def("scene", &PyEpisode::scene)
      .def_property_readonly("steps", &PyEpisode::steps)
      .def_property_readonly("horizon", [](const PyEpisode& e) { return e.spec().horizon; })
      .def_property_readonly("goal", [](const PyEpisode& e) { return State(e.spec().goal); })
      .def_property_readonly("control_period",
                             [](const PyEpisode& e) { return e.spec().control_period; })
      .def_property_readonly("bounds",
                             [](const PyEpisode& e) {
                               const EpisodeSpec& s = e.spec();
                               return py::make_tuple(s.position_bound, s.angle_bound,
                                                     s.speed_bound);
                             })
      .def_property_readonly("recorded_bodies", &PyEpisode::recorded_names);
}
