#!/usr/bin/env python3
"""Reruns a suite's [stability] episodes (execution noise) at other physics steps.

    scripts/noise_at_step.py STORE BACKEND GROUP EXPERIMENT [--substeps 32 128] [--peglab BIN]

Every distinct learned policy of GROUP on BACKEND in STORE (a suite's results.sqlite; a
bit-identical theta of the same learner counts once, as the report counts it) is run with
`peglab robustness EXPERIMENT --theta ...` under the noise grid of the full suite's
[stability] (sigma 0, 0.03, 0.1, 0.3, 1, 3 N; 20 episodes each; draw seed 1) at each
`task.substeps`, and the pooled successes and diverged episodes are printed per step and
sigma. At the suite's own step the counts are the report's, to the episode; the noise is
a force held over each control step, so it is the same process at every physics step.
Use it to see whether a verdict under noise survives refining dt (README "Disturbances").
"""

import argparse
import re
import sqlite3
import subprocess

SIGMAS = "[0,0.03,0.1,0.3,1,3]"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("store")
    ap.add_argument("backend")
    ap.add_argument("group")
    ap.add_argument("experiment")
    ap.add_argument("--substeps", type=int, nargs="+", default=[32, 128])
    ap.add_argument("--peglab", default="build/cli/peglab")
    args = ap.parse_args()
    db = sqlite3.connect(f"file:{args.store}?mode=ro", uri=True)
    rows = db.execute("SELECT learner, theta FROM learning_runs WHERE grp = ? AND backend = ? "
                      "AND learned = 1 ORDER BY learner, seed", (args.group, args.backend)).fetchall()
    policies = list(dict.fromkeys(rows))  # a repeated (learner, theta) counts once
    totals = {}
    for _, theta in policies:
        for substeps in args.substeps:
            out = subprocess.run(
                [args.peglab, "robustness", args.experiment, "--backends", args.backend,
                 "--theta", theta.replace(";", ","), "--set", "disturbance.kind=noise",
                 "--set", f"disturbance.magnitudes={SIGMAS}", "--set", "disturbance.samples=20",
                 "--set", "disturbance.seed=1", "--set", f"task.substeps={substeps}"],
                capture_output=True, text=True, check=True).stdout
            for sigma, k, n, d in re.findall(r"^\s+([\d.]+)\s+(\d+)/(\d+)\s+\[[^\]]+\]\s+(\d+)", out, re.M):
                t = totals.setdefault((substeps, float(sigma)), [0, 0, 0])
                t[0] += int(k)
                t[1] += int(n)
                t[2] += int(d)
    print(f"{args.backend} {args.group}: {len(policies)} distinct learned policies")
    for (substeps, sigma), (k, n, d) in sorted(totals.items()):
        print(f"substeps {substeps:4d} sigma {sigma:5}: {k}/{n} succeed, {d} diverged")


if __name__ == "__main__":
    main()
