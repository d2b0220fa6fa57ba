#!/usr/bin/env python3
"""Reruns a suite's [stability] or [robustness] episodes at other physics steps.

    scripts/disturbance_at_step.py STORE BACKEND GROUP [--table stability] [--substeps 32 128]
                                   [--peglab BIN]

Every distinct learned policy of learning group GROUP on BACKEND in STORE (a suite's
results.sqlite; a bit-identical theta of the same learner counts once, as the report
counts it) is run with `peglab robustness` under the disturbances of the suite's
[stability] (execution noise) or [robustness] (pushes) table, read from the suite file
the store recorded, at each `task.substeps`; the group's experiment file and its `sets`
come from the same suite file. Printed: the pooled successes and episodes flagged
diverged, per physics step and magnitude. At the suite's own step the counts are the
report's, to the episode; a disturbance is drawn per control step (noise) or in seconds
(pushes), so it is the same at every physics step. Use it to see whether a verdict
under disturbances survives refining dt (docs/disturbances.md).
"""

import argparse
import csv
import json
import os
import sqlite3
import subprocess
import tempfile
import tomllib


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ",".join(toml_value(x) for x in v) + "]"
    return repr(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("store")
    ap.add_argument("backend")
    ap.add_argument("group")
    ap.add_argument("--table", choices=["stability", "robustness"], default="stability")
    ap.add_argument("--substeps", type=int, nargs="+", default=[32, 128])
    ap.add_argument("--peglab", default="build/cli/peglab")
    args = ap.parse_args()
    db = sqlite3.connect(f"file:{args.store}?mode=ro", uri=True)
    meta = dict(db.execute("SELECT key, value FROM meta"))
    suite = tomllib.loads(meta["suite_file"])
    group = suite["learning"][args.group]
    experiment = os.path.join(os.path.dirname(meta["suite_path"]), group["experiment"])
    sets = [f"disturbance.{k}={toml_value(v)}" for k, v in suite[args.table].items() if k != "groups"]
    if args.table == "stability" and "kind" not in suite[args.table]:
        sets.append('disturbance.kind="noise"')
    sets += group.get("sets", [])
    rows = db.execute("SELECT learner, theta FROM learning_runs WHERE grp = ? AND backend = ? "
                      "AND learned = 1 ORDER BY learner, seed", (args.group, args.backend)).fetchall()
    policies = list(dict.fromkeys(rows))  # a repeated (learner, theta) counts once
    totals = {}
    for _, theta in policies:
        for substeps in args.substeps:
            with tempfile.TemporaryDirectory() as tmp:
                table = os.path.join(tmp, "robustness.csv")
                argv = [args.peglab, "robustness", experiment, "--backends", args.backend,
                        "--theta", theta.replace(";", ","), "--out", table]
                for s in sets + [f"task.substeps={substeps}"]:
                    argv += ["--set", s]
                subprocess.run(argv, stdout=subprocess.DEVNULL, check=True)  # its errors reach stderr
                with open(table, newline="") as f:
                    for row in csv.DictReader(f):  # the command's own CSV, one row per magnitude
                        t = totals.setdefault((substeps, float(row["magnitude"])), [0, 0, 0])
                        t[0] += int(row["successes"])
                        t[1] += int(row["samples"])
                        t[2] += int(row["diverged"])
    print(f"{args.backend} {args.group} [{args.table}]: {len(policies)} distinct learned policies")
    for (substeps, m), (k, n, d) in sorted(totals.items()):
        print(f"substeps {substeps:4d} magnitude {m:5}: {k}/{n} succeed, {d} diverged")


if __name__ == "__main__":
    main()
