"""peglab's Python module against the command line it shares its C++ with (issue 14)."""
import csv
import os
import subprocess
import sys

import numpy as np
import pytest

import peglab


def run_cli(cli, *args, tmp_path=None):
    """The CLI with an argument vector (no shell); returns (exit status, stdout, stderr)."""
    done = subprocess.run([cli, *args], capture_output=True, text=True, check=False)
    return done.returncode, done.stdout, done.stderr


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_the_catalog_lists_tasks_backends_policies_and_learners_with_their_parameters():
    tasks = {t["name"]: t for t in peglab.tasks()}
    assert "peg_insertion" in tasks and "push_box" in tasks
    slot = {p["name"]: p for p in tasks["peg_insertion"]["params"]}["slot_width"]
    assert slot["kind"] == "real" and slot["min"] <= slot["default"] <= slot["max"]
    assert tasks["peg_insertion"]["origin"] == "built-in"
    assert {"dmp", "linear_gaussian", "pd"} <= {p["name"] for p in peglab.policies()}
    assert {"fd", "reinforce", "pi2", "cmaes"} <= {lr["name"] for lr in peglab.learners()}
    assert peglab.built_backends(), "no backend built"
    assert peglab.__version__.count(".") == 2


@pytest.mark.parametrize("backend", peglab.built_backends())
def test_a_rollout_is_bit_identical_to_the_clis_csv(peglab_cli, tmp_path, backend):
    sets = {"policy.stiffness": 2.0, "policy.damping": 1.5}
    r = peglab.rollout("peg_insertion", backend=backend, policy="dmp", seed=3,
                       sets={**sets, "policy.exploration": 2, "policy.variance": 0.01})
    out = tmp_path / "rollout.csv"
    status, _, err = run_cli(peglab_cli, "rollout", "--task", "peg_insertion", "--backend", backend,
                             "--policy", "dmp", "--seed", "3", "--set", "policy.stiffness=2.0",
                             "--set", "policy.damping=1.5", "--set", "policy.exploration=2",
                             "--set", "policy.variance=0.01", "--out", str(out))
    assert status == 0, err
    rows = read_csv(out)
    steps = r["steps"]
    assert len(rows) == steps
    assert r["states"].shape == (steps + 1, 6) and r["states"].dtype == np.float64
    assert r["actions"].shape == (steps, 3)
    assert r["bodies"].shape == (steps + 1, 1, 6)
    cli_states = np.array([[float(row[k]) for k in ("x", "y", "theta", "vx", "vy", "omega")]
                           for row in rows])
    cli_actions = np.array([[float(row[k]) for k in ("fx", "fy", "torque")] for row in rows])
    record_fields = list(rows[0].keys())[13:]
    cli_records = np.array([[float(row[k]) for k in record_fields] for row in rows])
    # the CSV prints the shortest repr that reads back exactly: equality is bit equality
    assert np.array_equal(r["states"][:-1], cli_states)
    assert np.array_equal(r["actions"], cli_actions)
    assert np.array_equal(r["records"], cli_records)
    assert np.array_equal(r["contacts"], [int(row["contacts"]) for row in rows])
    assert r["cost"] > 0 and isinstance(r["success"], bool)


def test_bad_arguments_raise_value_and_type_errors_with_the_clis_messages(peglab_cli):
    status, _, err = run_cli(peglab_cli, "rollout", "--task", "no_such_task")
    assert status == 2
    with pytest.raises(ValueError) as raised:
        peglab.rollout("no_such_task")
    assert str(raised.value) in err
    assert "unknown task 'no_such_task'; known tasks:" in str(raised.value)
    status, _, err = run_cli(peglab_cli, "rollout", "--set", "policy.stiffness=-1")
    assert status == 2
    with pytest.raises(ValueError) as raised:
        peglab.rollout("peg_insertion", sets={"policy.stiffness": -1})
    assert str(raised.value) in err
    with pytest.raises(TypeError):
        peglab.rollout(42)
    with pytest.raises(ValueError, match="unknown backend"):
        peglab.World("no_such_engine")


@pytest.mark.parametrize("backend", peglab.built_backends())
def test_a_world_falls_and_rests_on_a_floor(backend):
    world = peglab.World(backend)
    world.set_gravity(0.0, -9.81)
    world.add_body("floor", 5.0, 0.5, y=-0.5, fixed=True)
    box = world.add_body("box", 0.25, 0.25, y=0.5)
    world.step(0.002, 1000)  # 2 s
    x, y, theta = world.pose(box)
    assert y == pytest.approx(0.25, abs=0.01)
    assert abs(x) < 1e-6 and abs(theta) < 1e-6
    contacts = world.contacts()
    assert contacts.shape[1] == 8 and contacts.shape[0] >= 1
    world.reset()
    assert world.pose(box) == pytest.approx((0.0, 0.5, 0.0))
    with pytest.raises(ValueError, match="no body 7"):
        world.pose(7)


def test_a_batch_runs_in_parallel_identically_and_matches_the_learning_runs_records(
        peglab_cli, source_dir, tmp_path):
    experiment = os.path.join(source_dir, "experiments", "seed_dmp.toml")
    one = peglab.Problem(experiment, jobs=1)
    two = peglab.Problem(experiment, jobs=2)
    assert one.parameter_count == 2 and one.task == "peg_insertion"
    thetas = one.initial[None, :] + np.linspace(-0.5, 0.5, 8)[:, None] * np.array([[1.0, -0.3]])
    a = one.evaluate(thetas)
    b = two.evaluate(thetas)
    assert np.array_equal(a["cost"], b["cost"]) and np.array_equal(a["success"], b["success"])
    assert a["cost"].shape == (8,) and a["cost"].dtype == np.float64
    # with the trajectories: the same arrays as one rollout of each row
    full = one.evaluate(thetas[:2], trajectories=True)
    assert full["states"].shape[0] == 2 and full["states"].shape[2] == 6
    assert full["actions"].shape[1] == full["states"].shape[1] - 1
    assert np.array_equal(full["cost"], a["cost"][:2])
    single = one.evaluate(thetas[1:2], trajectories=True)
    assert np.array_equal(single["states"][0], full["states"][1], equal_nan=True)
    steps = full["steps"][0]
    assert np.isfinite(full["states"][0, :steps + 1]).all()

    # drive the problem's own learner from Python: the same records as `peglab learn`
    status, _, err = run_cli(peglab_cli, "learn", experiment, "--learner", "pi2", "--set",
                             "experiment.max_iterations=3", "--out", str(tmp_path / "learn"))
    assert status == 0, err
    records = read_csv(tmp_path / "learn" / "learn.csv")
    problem = peglab.Problem(experiment, learner="pi2")
    learner = problem.make_learner()
    noise_free = [problem.evaluate(problem.initial[None, :])["cost"][0]]
    for iteration in (1, 2, 3):
        batch = problem.run_batch(learner.ask(), iteration=iteration)
        learner.tell(batch)
        noise_free.append(problem.evaluate(learner.parameters[None, :])["cost"][0])
    assert [float(r["noise_free_cost"]) for r in records] == noise_free[:len(records)]


def test_a_plugin_task_is_visible_from_python(example_plugin):
    path, sha = peglab.load_plugin(example_plugin)
    assert os.path.samefile(path, example_plugin) and len(sha) == 64
    tasks = {t["name"]: t for t in peglab.tasks()}
    assert tasks["corner_box"]["origin"].startswith("plugin ")
    r = peglab.rollout("corner_box", backend=peglab.built_backends()[0], policy="constant_push")
    assert r["success"]
    pusher = peglab.rollout("pusher_box", backend=peglab.built_backends()[0], policy="pd")
    assert pusher["body_names"] == ["pusher", "box"]
    assert np.array_equal(pusher["states"][:, 0], pusher["bodies"][:, 1, 0])  # sees the box


def test_the_readmes_cmaes_script_runs_and_reports(source_dir):
    # examples/python/cmaes_seed_dmp.py as docs/python.md shows it; seed 1 on Box2D finds
    # a successful sample in its first generation (measured; README lists seeds 1-10)
    script = os.path.join(source_dir, "examples", "python", "cmaes_seed_dmp.py")
    experiment = os.path.join(source_dir, "experiments", "seed_dmp.toml")
    done = subprocess.run([sys.executable, script, experiment, "box2d", "1"],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("learned at generation 1 (6 rollouts)"), done.stdout
