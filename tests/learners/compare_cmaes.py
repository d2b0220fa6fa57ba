#!/usr/bin/python3
"""peglab's CMA-ES against Debian's python3-cmaes (CyberAgent's `cmaes`, 2016 tutorial with
active CMA, as peglab's): evaluations to f < 1e-8 on sphere, ellipsoid (condition 1e6) and
Rosenbrock in 2, 5 and 10 dimensions, over SEEDS seeds each, same starts and sigma_0.

The statistics, per problem: both implementations reach the target on every seed within
100000 evaluations, except Rosenbrock, where each may miss on at most 10% of the seeds
(the local minimum near (-1, 1, ..., 1)); the ratio of the median evaluations (over the
seeds that reached it) lies in [0.8, 1.25]; and the inter-quartile ranges overlap. The two
use different random numbers, so equality is not expected: the medians of 20 runs differ
by a few percent between two seed sets of one implementation.

Usage: compare_cmaes.py PEGLAB_CMAES_EVALUATIONS SEEDS
"""
import csv
import io
import math
import statistics
import subprocess
import sys

import numpy as np

try:
    from cmaes import CMA
except ImportError:
    print("python3-cmaes is not installed: apt-get install python3-cmaes (scripts/install-deps.sh)")
    sys.exit(1)

TARGET = 1e-8
BUDGET = 100000


def sphere(x):
    return float(np.dot(x, x))


def ellipsoid(x):
    n = len(x)
    scales = np.array([10.0 ** (6.0 * i / (n - 1)) for i in range(n)])
    return float(np.dot(scales, x * x))


def rosenbrock(x):
    return float(np.sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1.0 - x[:-1]) ** 2))


PROBLEMS = {"sphere": (sphere, 3.0, 1.0), "ellipsoid": (ellipsoid, 3.0, 1.0),
            "rosenbrock": (rosenbrock, 0.0, 0.5)}


def python_evaluations(name, n, seed):
    f, start, sigma = PROBLEMS[name]
    es = CMA(mean=np.full(n, start), sigma=sigma, seed=seed)
    evaluations = 0
    while evaluations < BUDGET:
        solutions = []
        reached = None
        for _ in range(es.population_size):
            x = es.ask()
            value = f(x)
            solutions.append((x, value))
            if value < TARGET and reached is None:
                reached = evaluations + es.population_size
        evaluations += es.population_size
        if reached is not None:
            return reached
        es.tell(solutions)
    return -1


def quartiles(values):
    q = statistics.quantiles(values, n=4, method="inclusive")
    return q[0], statistics.median(values), q[2]


def main():
    exe, seeds = sys.argv[1], int(sys.argv[2])
    out = subprocess.run([exe, str(seeds)], check=True, capture_output=True, text=True).stdout
    peglab = {}
    for row in csv.DictReader(io.StringIO(out)):
        peglab.setdefault((row["function"], int(row["n"])), []).append(int(row["evaluations"]))
    failures = 0
    print(f"{'problem':<16} {'peglab median [IQR] reached':>34} {'python3-cmaes median [IQR] reached':>40} ratio")
    for name in PROBLEMS:
        for n in (2, 5, 10):
            ours = peglab[(name, n)]
            theirs = [python_evaluations(name, n, seed) for seed in range(1, seeds + 1)]
            allowed_misses = math.floor(0.1 * seeds) if name == "rosenbrock" else 0
            ours_ok = [e for e in ours if e > 0]
            theirs_ok = [e for e in theirs if e > 0]
            q_ours, q_theirs = quartiles(ours_ok), quartiles(theirs_ok)
            ratio = q_ours[1] / q_theirs[1]
            print(f"{name + ' ' + str(n):<16} {q_ours[1]:>10.0f} [{q_ours[0]:.0f}, {q_ours[2]:.0f}] {len(ours_ok):>3}/{seeds}"
                  f"{q_theirs[1]:>16.0f} [{q_theirs[0]:.0f}, {q_theirs[2]:.0f}] {len(theirs_ok):>3}/{seeds}   {ratio:.3f}")
            problems = []
            if seeds - len(ours_ok) > allowed_misses:
                problems.append(f"peglab missed the target on {seeds - len(ours_ok)} seeds")
            if seeds - len(theirs_ok) > allowed_misses:
                problems.append(f"python3-cmaes missed the target on {seeds - len(theirs_ok)} seeds")
            if not 0.8 <= ratio <= 1.25:
                problems.append(f"median ratio {ratio:.3f} outside [0.8, 1.25]")
            if q_ours[2] < q_theirs[0] or q_theirs[2] < q_ours[0]:
                problems.append("the inter-quartile ranges do not overlap")
            for p in problems:
                print(f"FAIL {name} n={n}: {p}")
                failures += 1
    if failures:
        print(f"{failures} failure(s)")
        sys.exit(1)
    print("CMA-ES: peglab and python3-cmaes agree on all 9 problems")


if __name__ == "__main__":
    main()
