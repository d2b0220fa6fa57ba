"""What the Python door costs (issue 14), measured side by side in one run:

- step_ratio: one episode driven through peglab.gym's env.step (the PD policy computed in
  numpy) against the same episode in the C++ rollout loop (peglab.rollout, policy pd),
  per control step; the fastest of REPEATS alternated runs each;
- batch_ratio: Problem.evaluate of K parameter vectors (the whole Python call: argument
  conversion, GIL release, result arrays) against the C++ batch inside it (its own
  steady-clock time, returned as "seconds").

Usage: PYTHONPATH=build/python /usr/bin/python3 python/bench/bench_python.py [REPEATS]
"""
import sys
import time

import numpy as np

import peglab
from peglab.gym import PeglabEnv

REPEATS = int(sys.argv[1]) if len(sys.argv) > 1 else 5
K, D = 1.0, 0.5  # the pd policy's defaults


def gym_episode(env, goal):
    obs, _ = env.reset()
    steps = 0
    while True:
        action = -K * (obs[:3] - goal[:3]) - D * obs[3:]
        obs, _, terminated, truncated, _ = env.step(action)
        steps += 1
        if terminated or truncated:
            return steps


for backend in peglab.built_backends():
    env = PeglabEnv("peg_insertion", backend=backend)
    goal = env._episode.goal
    best_gym = best_cpp = float("inf")
    steps = None
    for _ in range(REPEATS):
        start = time.perf_counter()
        steps = gym_episode(env, goal)
        best_gym = min(best_gym, time.perf_counter() - start)
        start = time.perf_counter()
        r = peglab.rollout("peg_insertion", backend=backend, policy="pd")
        best_cpp = min(best_cpp, time.perf_counter() - start)
    assert r["steps"] == steps
    problem = peglab.Problem("experiments/seed_dmp.toml", backend=backend, jobs=1)
    thetas = problem.initial[None, :] + np.linspace(-0.3, 0.3, 8)[:, None]
    best_call, best_inner = float("inf"), float("inf")
    for _ in range(REPEATS):
        start = time.perf_counter()
        result = problem.evaluate(thetas)
        call = time.perf_counter() - start
        if call < best_call:
            best_call, best_inner = call, result["seconds"]
    print(f"{backend:7s} step: gym {1e6 * best_gym / steps:8.1f} us/control step, "
          f"C++ loop {1e6 * best_cpp / steps:8.1f}, step_ratio {best_gym / best_cpp:.3f}; "
          f"batch of {len(thetas)}: call {1e3 * best_call:7.2f} ms, C++ {1e3 * best_inner:7.2f} ms, "
          f"batch_ratio {best_call / best_inner:.4f}")
