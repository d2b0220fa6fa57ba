"""No call order or argument crashes the interpreter (issue 28): random sequences of calls
on peglab's objects with random arguments, NaN, infinities and huge integers among them
(Debian's python3-hypothesis). Each call either works or raises ValueError, RuntimeError,
TypeError or OverflowError; a crash would end this process and fail the test command."""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import peglab

ALLOWED = (ValueError, RuntimeError, TypeError, OverflowError)
# plausible values (most calls then do something) beside NaN, infinities and extremes
NUMBERS = st.one_of(st.floats(min_value=-2.0, max_value=2.0),
                    st.integers(min_value=0, max_value=3),
                    st.floats(allow_nan=True, allow_infinity=True),
                    st.integers(min_value=-(2**70), max_value=2**70))
EXAMPLES = 200  # per test (and engine); each example makes 3 to 20 calls
CALLS = {"examples": 0, "calls": 0}  # counted for the closing note
# the same examples on every run (no example database written into the tree): a test that
# can fail only on some runs would not tell a regression from luck; searched wider by hand
# with EXAMPLES = 1500 and random seeds (2 x 64 000 calls, no crash)
SETTINGS = dict(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow])


@pytest.fixture(scope="module", autouse=True)
def report_the_number_of_calls():
    yield
    # after the module's tests: the count the closing note gives (pytest -s shows it)
    print(f"\nrandom call orders: {CALLS['examples']} examples, {CALLS['calls']} calls")


def call(f, *args):
    CALLS["calls"] += 1
    try:
        return f(*args)
    except ALLOWED:
        return None


EPISODE_CALLS = ["reset", "step", "success", "trajectory", "scene", "steps"]


@settings(**SETTINGS)
@given(st.lists(st.tuples(st.sampled_from(EPISODE_CALLS), st.lists(NUMBERS, min_size=0, max_size=4)),
                min_size=3, max_size=20),
       st.sampled_from([2, 300]))
def test_an_episode_survives_any_call_order(calls, horizon):
    CALLS["examples"] += 1
    episode = peglab.Episode("peg_insertion", "box2d", {"task.horizon": horizon})
    for name, args in calls:
        if name == "step":
            call(episode.step, args)
        elif name == "steps":
            CALLS["calls"] += 1
            assert episode.steps >= 0
        else:
            call(getattr(episode, name))


WORLD_CALLS = ["add_body", "set_gravity", "apply_wrench", "step", "pose", "velocity", "contacts",
               "reset"]


@pytest.mark.parametrize("backend", peglab.built_backends())
@settings(**SETTINGS)
@given(st.lists(st.tuples(st.sampled_from(WORLD_CALLS), st.lists(NUMBERS, min_size=4, max_size=4)),
                min_size=3, max_size=20))
def test_a_world_survives_any_call_order(backend, calls):
    CALLS["examples"] += 1
    world = peglab.World(backend)
    for name, (a, b, c, d) in calls:
        if name == "add_body":
            call(world.add_body, "b", a, b, c, d)
        elif name == "set_gravity":
            call(world.set_gravity, a, b)
        elif name == "apply_wrench":
            call(world.apply_wrench, a, b, c, d)
        elif name == "step":
            # a bounded step count: the call must not crash, not take minutes
            count = int(d) if isinstance(d, int) and 1 <= d <= 50 else 1
            call(world.step, a if not isinstance(a, float) or not a > 0.1 else 0.01, count)
        elif name in ("pose", "velocity"):
            call(getattr(world, name), a)
        else:
            call(getattr(world, name))


@settings(**SETTINGS)
@given(NUMBERS)
def test_a_rollout_seed_is_checked_not_wrapped(seed):
    CALLS["examples"] += 1
    CALLS["calls"] += 1
    if isinstance(seed, int) and 0 <= seed < 2**64:
        return  # a valid seed: a rollout each would make the test slow, test_api checks them
    with pytest.raises((ValueError, TypeError)):
        peglab.rollout("peg_insertion", seed=seed, sets={"task.horizon": 2})


def test_the_found_crashes_now_raise():
    episode = peglab.Episode("peg_insertion")
    for method in (episode.success, episode.trajectory):
        with pytest.raises(RuntimeError, match="call reset\\(\\) first"):
            method()
    with pytest.raises(RuntimeError, match="call reset\\(\\) first"):
        episode.step([0.0, 0.0, 0.0])
    episode.reset()
    with pytest.raises(ValueError, match="finite"):
        episode.step([math.nan, 0.0, 0.0])
    world = peglab.World("box2d")
    body = world.add_body("b", 0.1, 0.1)
    with pytest.raises(ValueError, match="fx must be a finite number"):
        world.apply_wrench(body, math.nan, 0.0)
    with pytest.raises(ValueError, match=r"seed must be an integer in \[0, 2\^64 - 1\], got -1"):
        peglab.rollout("peg_insertion", seed=-1)


def test_a_batch_is_capped_and_its_iteration_checked(source_dir):
    problem = peglab.Problem(f"{source_dir}/tests/cli/mini_dmp.toml")
    with pytest.raises(ValueError, match="a batch holds at most 10000 rows"):
        problem.run_batch(np.zeros((10001, problem.parameter_count)))
    with pytest.raises(ValueError, match=r"iteration must be an integer in \[0, 2\^64 - 1\]"):
        problem.run_batch(np.zeros((1, problem.parameter_count)), iteration=-1)
    with pytest.raises(ValueError, match="seed must be an integer"):
        peglab.Problem(f"{source_dir}/tests/cli/mini_dmp.toml", seed=-3)
