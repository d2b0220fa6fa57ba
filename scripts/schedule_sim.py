#!/usr/bin/env python3
"""Predicts a suite's wall time on many cores from the unit durations in a results store.

    scripts/schedule_sim.py MEASURED.sqlite [--cores 8 32 128] [--coordinator-ms 1.0]

MEASURED is a store written by peglab >= 0.5 (runs.seconds: each unit's wall time where
it ran; runs.phase: 1 for the units that need no other unit's result, 2 for those built
from phase 1's; runs.expected_cost: the physics steps the coordinator ordered it by).
Nothing here knows a study: the phases and costs come from the store. Three ways to run
the suite are simulated, each in two phases with a barrier between them:

  queue, largest first  peglab under MPI: one coordinator hands the next unit to the first
                        free worker, largest expected_cost first; every result costs the
                        coordinator --coordinator-ms, one at a time
  queue, suite order    the same queue in the suite's order (what --jobs does in one process)
  static shards         `suite --shard K/N` on N one-core tasks (unit i of phase 1 to shard
                        i mod N), then `peglab merge` running phase 2 on one node of
                        --merge-cores

and the lower bound max(total work / cores, longest unit) per phase. A larger suite is
modelled by measuring it: a shard of it (`--shard 1/20`) has the durations of its units.
"""

import argparse
import heapq
import sqlite3
import sys


def load(path):
    return sqlite3.connect(f"file:{path}?mode=ro", uri=True)


def measured_units(db):
    """(key, kind, phase, seconds, expected_cost) in commit order (the suite's order within
    a phase, as peglab plans it)."""
    columns = {row[1] for row in db.execute("PRAGMA table_info(runs)")}
    if "phase" not in columns:
        sys.exit("schedule_sim: the store has no runs.phase: it was made before peglab 0.5")
    rows = db.execute(
        "SELECT key, kind, phase, seconds, expected_cost FROM runs ORDER BY rowid").fetchall()
    missing = [r[0] for r in rows if r[3] is None or r[2] is None]
    if missing:
        sys.exit(f"schedule_sim: {len(missing)} units have no duration or phase (e.g. "
                 f"{missing[0]})")
    return rows


def suite_order(units):
    """Phase 1, then phase 2, each in commit order."""
    return sorted(units, key=lambda u: u[2])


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
    """units: (key, kind, phase, seconds, expected_cost) in suite order."""
    out = {}
    phases = [[u for u in units if u[2] == 1], [u for u in units if u[2] != 1]]
    largest = [sorted(p, key=lambda u: -(u[4] if u[4] is not None else u[3])) for p in phases]
    secs = lambda p: [u[3] for u in p]
    out["queue, largest first"] = sum(dynamic(secs(p), cores, coordinator_s) for p in largest)
    out["queue, suite order"] = sum(dynamic(secs(p), cores, coordinator_s) for p in phases)
    out["static shards"] = static(secs(phases[0]), cores) + dynamic(secs(phases[1]), merge_cores, 0.0)
    out["lower bound"] = sum(bound(secs(p), cores) for p in phases)
    return out


def table(title, units, cores_list, coordinator_s, merge_cores):
    work = sum(u[3] for u in units)
    print(f"\n{title}: {len(units)} units, {work / 3600:.2f} core-hours of work, "
          f"longest unit {max(u[3] for u in units) / 60:.1f} min")
    names = ["queue, largest first", "queue, suite order", "static shards", "lower bound"]
    print(f"{'cores':>6} " + " ".join(f"{n:>22}" for n in names))
    for cores in cores_list:
        r = simulate(units, cores, coordinator_s, merge_cores)
        print(f"{cores:>6} " + " ".join(f"{r[n] / 60:>18.1f} min" for n in names))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("measured", help="a results.sqlite written by peglab >= 0.5")
    p.add_argument("--cores", type=int, nargs="+", default=[8, 32, 128])
    p.add_argument("--coordinator-ms", type=float, default=1.0,
                   help="the coordinator's time per result (peglab prints it under MPI)")
    p.add_argument("--merge-cores", type=int, default=8, help="cores of the node that merges shards")
    a = p.parse_args()
    units = suite_order(measured_units(load(a.measured)))
    table(f"measured ({a.measured})", units, [2] + a.cores, a.coordinator_ms / 1e3, a.merge_cores)


if __name__ == "__main__":
    main()
