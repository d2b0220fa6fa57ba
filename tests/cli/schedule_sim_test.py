#!/usr/bin/env python3
"""Known answers for scripts/schedule_sim.py (issue 13): the schedules on small unit sets
worked out by hand, the phase barrier, the coordinator's time, and the store reader.
Usage: schedule_sim_test.py SOURCE_DIR"""

import importlib.util
import os
import sqlite3
import sys
import tempfile
import unittest

spec = importlib.util.spec_from_file_location(
    "schedule_sim", os.path.join(sys.argv.pop(1), "scripts", "schedule_sim.py"))
sim = importlib.util.module_from_spec(spec)
spec.loader.exec_module(sim)


def unit(key, phase, seconds, expected=None):
    return (key, "unit", phase, seconds, expected)


class Schedules(unittest.TestCase):
    def test_queue_in_order_of_arrival(self):
        # 2 workers, durations 2 2 2 3 3: the third 2 goes at t=2, then 3 at 2 (ends 5),
        # the last 3 at 4 (ends 7)
        self.assertAlmostEqual(sim.dynamic([2, 2, 2, 3, 3], 2, 0.0), 7.0)

    def test_largest_first_reaches_the_bound(self):
        # 3 3 2 2 2 on 2 workers: 3|3, then 2|2 at 3, the last 2 at 5 -> 7; the bound is
        # max(12/2, 3) = 6, which no list schedule of these meets
        self.assertAlmostEqual(sim.dynamic([3, 3, 2, 2, 2], 2, 0.0), 7.0)
        self.assertAlmostEqual(sim.bound([3, 3, 2, 2, 2], 2), 6.0)
        # 4 3 3 2 on 2 workers: 4|3, 3 at 3 (ends 6), 2 at 4 (ends 6) -> 6 = 12/2
        self.assertAlmostEqual(sim.dynamic([4, 3, 3, 2], 2, 0.0), 6.0)

    def test_static_shards(self):
        # unit i to shard i mod 2: (2 + 2 + 3) and (2 + 3)
        self.assertAlmostEqual(sim.static([2, 2, 2, 3, 3], 2), 7.0)
        self.assertAlmostEqual(sim.static([5, 1, 1, 1], 2), 6.0)

    def test_coordinator_time_is_serial(self):
        # one worker, two 1 s units, 1 s of coordinator time per result: 1+1, 1+1
        self.assertAlmostEqual(sim.dynamic([1, 1], 1, 1.0), 4.0)
        # two workers finish together: the coordinator handles them one after the other
        self.assertAlmostEqual(sim.dynamic([1, 1], 2, 0.5), 2.0)

    def test_phases_meet_at_a_barrier(self):
        units = [unit("learn/a", 1, 4, 4), unit("learn/b", 1, 1, 1),
                 unit("transfer/a", 2, 1, 1), unit("transfer/b", 2, 1, 1)]
        r = sim.simulate(units, 2, 0.0, 8)
        # phase 1 ends at 4 (not 1 + ...): phase 2 starts there, both at once -> 5
        self.assertAlmostEqual(r["queue, largest first"], 5.0)
        self.assertAlmostEqual(r["lower bound"], 4.0 + 1.0)

    def test_the_phase_comes_from_the_store_not_the_kind(self):
        # a unit of any kind marked phase 2 waits for the barrier
        units = [unit("a", 1, 4, 4), unit("b", 1, 1, 1), ("c", "anything", 2, 1, 1)]
        r = sim.simulate(units, 2, 0.0, 8)
        # after the barrier at 4 -> 5; in phase 1 it would fit beside the 4 and end at 4
        self.assertAlmostEqual(r["queue, largest first"], 5.0)
        self.assertEqual([u[0] for u in sim.suite_order([units[2], units[0]])], ["a", "c"])

    def test_largest_first_uses_the_expected_cost_not_the_duration(self):
        # the estimate puts the short unit first: its order, not the true durations
        units = [unit("learn/a", 1, 1, 10), unit("learn/b", 1, 1, 10), unit("learn/c", 1, 4, 1)]
        r = sim.simulate(units, 2, 0.0, 8)
        self.assertAlmostEqual(r["queue, largest first"], 5.0)  # 1|1, then 4 at 1


class Store(unittest.TestCase):
    def test_reads_durations_and_phases_and_refuses_a_store_without_them(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "results.sqlite")
            db = sqlite3.connect(path)
            db.execute("CREATE TABLE runs(key TEXT PRIMARY KEY, kind TEXT, finished_at TEXT, "
                       "unit_id TEXT, phase INTEGER, seconds REAL, expected_cost REAL)")
            db.execute("INSERT INTO runs VALUES('learn/g/box2d/pi2/1', 'learning', '', 'x', 1, "
                       "2.5, 7)")
            db.commit()
            got = sim.load(path)
            self.assertEqual(sim.measured_units(got),
                             [("learn/g/box2d/pi2/1", "learning", 1, 2.5, 7.0)])
            db.execute("INSERT INTO runs VALUES('learn/g/box2d/pi2/2', 'learning', '', 'y', 1, "
                       "NULL, 7)")
            db.commit()
            with self.assertRaises(SystemExit):
                sim.measured_units(sim.load(path))
            old = os.path.join(d, "old.sqlite")
            db = sqlite3.connect(old)
            db.execute("CREATE TABLE runs(key TEXT PRIMARY KEY, kind TEXT, finished_at TEXT, "
                       "unit_id TEXT, seconds REAL, expected_cost REAL)")
            db.commit()
            with self.assertRaises(SystemExit):
                sim.measured_units(sim.load(old))


if __name__ == "__main__":
    unittest.main()
