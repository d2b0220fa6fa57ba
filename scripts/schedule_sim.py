#!/usr/bin/env python3
"""Predicts a suite's wall time on many cores from the unit durations in a results store.

    scripts/schedule_sim.py MEASURED.sqlite [--predict FULL.sqlite] [--cores 8 32 128]

MEASURED is a store written by peglab >= 0.4 (runs.seconds: each unit's wall time where
it ran; runs.expected_cost: the physics steps the coordinator ordered it by). Three ways
to run the suite are simulated, each in two phases with a barrier between them (phase 2,
transfer/filmstrip/robustness/stability/probes, is built from phase 1's results):

  queue, largest first  peglab under MPI: one coordinator hands the next unit to the first
                        free worker, largest expected_cost first; every result costs the
                        coordinator --coordinator-ms, one at a time
  queue, suite order    the same queue in the suite's order (what --jobs does in one process)
  static shards         `suite --shard K/N` on N one-core tasks (unit i to shard i mod N),
                        then `peglab merge` running phase 2 on one node of --merge-cores

and the lower bound max(total work / cores, longest unit) per phase.

--predict FULL.sqlite --plan PLAN.csv models a larger run of the same experiment files (the full suite,
whose store has no durations, from peglab < 0.4) from MEASURED's rates: a learning run
costs the seconds per rollout that MEASURED's runs of the same group (dmp_seed_updates:
dmp's), engine and learner took, times the rollouts FULL's run made; arrows scale with
their count x rollouts per arrow; every other unit takes what the same key (or, for
transfer and robustness, the mean of its group and engine) took in MEASURED; its units are
handed out by the expected costs PLAN.csv gives (`peglab suite FULL_SUITE --plan`, the
coordinator's own estimate), phase 2's by MEASURED's of the same kind. The model is
checked against FULL's own span of finished_at on the cores it ran with (--full-cores).
"""

import argparse
import csv
import heapq
import sqlite3
import statistics
import sys
import tomllib
from collections import defaultdict

PHASE2 = {"transfer", "filmstrip", "robustness", "stability", "probe"}


def load(path):
    return sqlite3.connect(f"file:{path}?mode=ro", uri=True)


def measured_units(db):
    """(key, kind, seconds, expected_cost) in commit order."""
    rows = db.execute(
        "SELECT key, kind, seconds, expected_cost FROM runs ORDER BY rowid").fetchall()
    missing = [r[0] for r in rows if r[2] is None]
    if missing:
        sys.exit(f"schedule_sim: {len(missing)} runs have no duration (e.g. {missing[0]}): "
                 "the store was made before peglab 0.4")
    return rows


def suite_order(units):
    """The suite's order: peglab's plan lists learning, sensitivity, dimensions, refinement,
    landscape, arrows; commit order within a kind follows it closely (rowid)."""
    rank = {"learning": 0, "sensitivity": 0, "dimensions": 0, "refinement": 1, "landscape": 2,
            "arrows": 2, "transfer": 3, "filmstrip": 3, "robustness": 4, "stability": 4,
            "probe": 5}
    return sorted(units, key=lambda u: rank.get(u[1], 9))


def dynamic(durations, workers, coordinator_s):
    """Makespan of a work queue: the first free worker takes the next duration; each result
    is handled by one coordinator, one at a time, before that worker gets more."""
    queue = list(durations)
    running = []
    for w in range(min(workers, len(queue))):
        heapq.heappush(running, (queue[w], w))
    nxt = min(workers, len(queue))
    coordinator_free = 0.0
    end = 0.0
    while running:
        finish, w = heapq.heappop(running)
        coordinator_free = max(coordinator_free, finish) + coordinator_s
        end = max(end, coordinator_free)
        if nxt < len(queue):
            heapq.heappush(running, (coordinator_free + queue[nxt], w))
            nxt += 1
    return end


def static(durations, shards):
    loads = [0.0] * shards
    for i, d in enumerate(durations):
        loads[i % shards] += d
    return max(loads) if durations else 0.0


def bound(durations, cores):
    return max(sum(durations) / cores, max(durations, default=0.0))


def simulate(units, cores, coordinator_s, merge_cores):
    """units: (key, kind, seconds, expected_cost) in suite order."""
    out = {}
    phases = [[u for u in units if u[1] not in PHASE2], [u for u in units if u[1] in PHASE2]]
    largest = [sorted(p, key=lambda u: -(u[3] if u[3] is not None else u[2])) for p in phases]
    secs = lambda p: [u[2] for u in p]
    out["queue, largest first"] = sum(dynamic(secs(p), cores, coordinator_s) for p in largest)
    out["queue, suite order"] = sum(dynamic(secs(p), cores, coordinator_s) for p in phases)
    out["static shards"] = static(secs(phases[0]), cores) + dynamic(secs(phases[1]), merge_cores, 0.0)
    out["lower bound"] = sum(bound(secs(p), cores) for p in phases)
    return out


def expected_costs(plan_path, mdb):
    """The coordinator's order for FULL's units: phase 1's expected costs from
    `peglab suite FULL_SUITE --plan` (the same code as the coordinator), phase 2's from
    MEASURED's units of the same kind and group (the estimate depends on nothing else)."""
    costs = {}
    if plan_path:
        with open(plan_path) as f:
            for row in csv.DictReader(f):
                costs[row["key"]] = float(row["expected_cost"])
    by_kind = defaultdict(list)
    for key, kind, expected in mdb.execute("SELECT key, kind, expected_cost FROM runs"):
        if expected is not None:
            by_kind[(kind, key.split("/")[1])].append(expected)
    return costs, {k: statistics.mean(v) for k, v in by_kind.items()}


def full_model(measured, full_db, plan_path=None):
    """Durations of FULL's units from MEASURED's rates (see the module's docstring)."""
    mdb = measured
    planned, kind_costs = expected_costs(plan_path, mdb)
    per_rollout = {}
    for key, seconds in mdb.execute("SELECT key, seconds FROM runs WHERE kind = 'learning'"):
        _, grp, backend, learner, _ = key.split("/")
        (rollouts,) = mdb.execute(
            "SELECT max(rollouts) + count(*) FROM learning_iterations WHERE key = ?", (key,)).fetchone()
        per_rollout.setdefault((grp, backend, learner), []).append(seconds / rollouts)
    rate = {k: statistics.mean(v) for k, v in per_rollout.items()}
    seconds_of = dict(mdb.execute("SELECT key, seconds FROM runs"))
    group_mean = defaultdict(list)
    for key, seconds in seconds_of.items():
        parts = key.split("/")
        if parts[0] in ("transfer", "robustness"):
            group_mean[(parts[0], parts[1], parts[2])].append(seconds)

    def arrow_work(db, backend, learner):
        text = dict(db.execute("SELECT key, value FROM meta"))["suite_file"]
        rollouts = tomllib.loads(text).get("landscape", {}).get("arrow_rollouts", 30)
        (count,) = db.execute("SELECT count(*) FROM arrows WHERE backend = ? AND learner = ?",
                              (backend, learner)).fetchone()
        return count * rollouts

    units = []
    for key, kind in full_db.execute("SELECT key, kind FROM runs ORDER BY rowid"):
        parts = key.split("/")
        like = lambda grp: "dmp" if grp == "dmp_seed_updates" else grp
        if kind == "learning":
            grp, backend, learner = like(parts[1]), parts[2], parts[3]
            (rollouts,) = full_db.execute(
                "SELECT max(rollouts) + count(*) FROM learning_iterations WHERE key = ?", (key,)).fetchone()
            seconds = rate[(grp, backend, learner)] * rollouts
        elif kind == "arrows":
            backend, learner = parts[1], parts[2]
            seconds = seconds_of[key] * arrow_work(full_db, backend, learner) / arrow_work(mdb, backend, learner)
        elif kind in ("transfer", "robustness"):
            seconds = statistics.mean(group_mean[(parts[0], like(parts[1]), parts[2])])
        else:
            seconds = seconds_of[key]
        expected = planned.get(key)
        if expected is None:
            expected = kind_costs.get((kind, like(parts[1]) if len(parts) > 1 else ""))
        units.append((key, kind, seconds, expected))
    missing = [u[0] for u in units if u[3] is None]
    if missing:
        sys.exit(f"schedule_sim: no expected cost for {len(missing)} units (e.g. {missing[0]}): "
                 "give --plan with `peglab suite FULL_SUITE --plan > plan.csv`")
    return units


def span_seconds(db):
    first, last = db.execute("SELECT min(finished_at), max(finished_at) FROM runs").fetchone()
    (s,) = db.execute("SELECT (julianday(?) - julianday(?)) * 86400", (last, first)).fetchone()
    return s


def table(title, units, cores_list, coordinator_s, merge_cores):
    work = sum(u[2] for u in units)
    print(f"\n{title}: {len(units)} units, {work / 3600:.2f} core-hours of work, "
          f"longest unit {max(u[2] for u in units) / 60:.1f} min")
    names = ["queue, largest first", "queue, suite order", "static shards", "lower bound"]
    print(f"{'cores':>6} " + " ".join(f"{n:>22}" for n in names))
    for cores in cores_list:
        r = simulate(units, cores, coordinator_s, merge_cores)
        print(f"{cores:>6} " + " ".join(f"{r[n] / 60:>18.1f} min" for n in names))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("measured", help="a results.sqlite written by peglab >= 0.4")
    p.add_argument("--predict", help="a larger run's results.sqlite (no durations needed)")
    p.add_argument("--plan", help="`peglab suite FULL_SUITE --plan` output: the coordinator's "
                   "expected costs for --predict's units")
    p.add_argument("--cores", type=int, nargs="+", default=[8, 32, 128])
    p.add_argument("--coordinator-ms", type=float, default=1.0,
                   help="the coordinator's time per result (peglab prints it under MPI)")
    p.add_argument("--merge-cores", type=int, default=8, help="cores of the node that merges shards")
    p.add_argument("--full-cores", type=int, default=2, help="cores FULL ran on, to check the model")
    a = p.parse_args()
    db = load(a.measured)
    units = suite_order(measured_units(db))
    c = a.coordinator_ms / 1e3
    table(f"measured ({a.measured})", units, [2] + a.cores, c, a.merge_cores)
    if a.predict:
        full_db = load(a.predict)
        modelled = suite_order(full_model(db, full_db, a.plan))
        check = simulate(modelled, a.full_cores, c, a.merge_cores)["queue, suite order"]
        print(f"\nmodel check: {a.predict} predicted {check / 60:.1f} min on {a.full_cores} cores; "
              f"its finished_at span is {span_seconds(full_db) / 60:.1f} min")
        table(f"modelled ({a.predict})", modelled, a.cores, c, a.merge_cores)


if __name__ == "__main__":
    main()
