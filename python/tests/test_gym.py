"""peglab.gym: the Gymnasium contract, with or without gymnasium installed."""
import numpy as np
import pytest

import peglab
from peglab.gym import PeglabEnv

BACKEND = peglab.built_backends()[0]


def test_reset_and_step_follow_the_gymnasium_contract():
    env = PeglabEnv("peg_insertion", backend=BACKEND)
    result = env.reset(seed=0)
    assert isinstance(result, tuple) and len(result) == 2
    obs, info = result
    assert isinstance(info, dict)
    assert obs.shape == env.observation_space.shape == (6,) and obs.dtype == np.float64
    assert env.action_space.shape == (3,)
    assert env.observation_space.contains(obs)
    step = env.step(np.zeros(3))
    assert len(step) == 5
    obs, reward, terminated, truncated, info = step
    assert obs.shape == (6,) and obs.dtype == np.float64
    assert isinstance(reward, float) and reward <= 0.0
    assert terminated is False and truncated is False
    assert info["step"] == 1
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(2))


def test_reset_with_a_seed_repeats_the_episode_to_the_bit():
    env = PeglabEnv("peg_insertion", backend=BACKEND)

    def episode(seed):
        obs, _ = env.reset(seed=seed)
        seen = [obs]
        for _ in range(20):
            obs, *_ = env.step(env.action_space.sample() if np.isfinite(
                env.action_space.high).all() else np.array([0.5, -1.0, 0.1]))
            seen.append(obs)
        return np.array(seen)

    assert np.array_equal(episode(5), episode(5))


def test_an_episode_is_truncated_at_the_horizon_and_terminated_when_it_diverges():
    env = PeglabEnv("push_box", backend=BACKEND)
    env.reset()
    steps, truncated = 0, False
    while not truncated:
        obs, reward, terminated, truncated, info = env.step(np.array([0.2, 0.0, 0.0]))
        assert not terminated
        steps += 1
    assert steps == env._episode.horizon and "success" in info
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(3))
    env.reset()
    # a non-finite action is refused, as rollouts and batches refuse it (issue 28), and the
    # episode goes on
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0, 0.0]))
    obs, reward, terminated, truncated, info = env.step(np.zeros(3))
    assert np.isfinite(obs).all() and np.isfinite(reward) and not terminated
    # a blow-up is flagged by the divergence guard: a huge finite force on an engine in
    # double precision (Box2D caps a body's travel per step at 2 m, so it never blows up)
    if "ode" in peglab.built_backends():
        blown = PeglabEnv("peg_insertion", backend="ode")
        blown.reset(seed=0)
        obs, reward, terminated, truncated, info = blown.step(np.array([1e300, 0.0, 0.0]))
        assert terminated and not truncated and info["diverged"]
        obs, info = blown.reset()  # and the world is whole again
        assert np.isfinite(obs).all()


def test_the_gym_rollout_equals_the_c_plus_plus_rollout_of_the_same_actions():
    # actions from a peglab rollout, replayed through env.step: the same states
    r = peglab.rollout("peg_insertion", backend=BACKEND, policy="pd")
    env = PeglabEnv("peg_insertion", backend=BACKEND)
    obs, _ = env.reset()
    states = [obs]
    for action in r["actions"]:
        obs, *_ = env.step(action)
        states.append(obs)
    assert np.array_equal(np.array(states), r["states"])


def test_render_draws_the_scene():
    env = PeglabEnv("peg_insertion", backend=BACKEND, render_mode="rgb_array")
    env.reset()
    image = env.render()
    assert image.ndim == 3 and image.shape[2] == 3 and image.dtype == np.uint8
    assert (image != 255).any(), "nothing drawn"
    with pytest.raises(ValueError):
        PeglabEnv("peg_insertion", render_mode="human")
