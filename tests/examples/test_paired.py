#!/usr/bin/env python3
"""examples/fidelity/paired.py on constructed sweeps: the paired interval, the pooling of
--within, and the --plan figure, against hand-worked answers and a Monte Carlo of the rule it
plans for (normal pairs, the Student-t interval)."""
import csv
import math
import os
import random
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "examples", "fidelity", "paired.py")
sys.dont_write_bytecode = True  # no __pycache__ beside the example
sys.path.insert(0, os.path.dirname(SCRIPT))
import paired  # noqa: E402


def write_sweep(root, name, rows):
    """root/name/sweep/members.csv with columns seed, status, group, a_1g, a_80g."""
    path = os.path.join(root, name, "sweep", "members.csv")
    os.makedirs(os.path.dirname(path))
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["member", "group", "seed", "status", "a_1g", "a_80g"])
        for k, (seed, status, a1, a80) in enumerate(rows):
            w.writerow([k, 0, seed, status, a1, a80])
    return path


def run(*args):
    p = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


class Paired(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        # differences 1 g - 80 g: 1, 2, 3 in one sweep, 4, 5 in another; a failed member and
        # a missing value are left out
        self.a = write_sweep(self.tmp.name, "A", [(1, "done", 11, 10), (2, "done", 12, 10),
                                                  (3, "done", 13, 10), (4, "failed", 99, 0),
                                                  (5, "done", "", 10)])
        self.b = write_sweep(self.tmp.name, "B", [(1, "done", 24, 20), (2, "done", 25, 20)])

    def tearDown(self):
        self.tmp.cleanup()

    def test_within_pools_the_beds_and_gives_the_t_interval(self):
        rc, out = run("--within", "a_1g", "a_80g", self.a, self.b)
        self.assertEqual(rc, 0, out)
        self.assertIn("over 5 beds", out)
        # mean 3, sd sqrt(2.5) = 1.581, half-width t(0.975, 4) sd / sqrt(5) = 1.963
        self.assertIn("mean 3, sd 1.581, 95 % interval [1.037, 4.963]: expected", out)

    def test_quadruples_pool_their_seed_pairs(self):
        # (A a_1g - B a_80g) on seeds 1, 2: -9, -8; (B a_1g - A a_80g): 14, 15. Pooled: mean 3,
        # sd sqrt(530 / 3) = 13.29, half-width t(0.975, 3) sd / 2 = 21.15
        rc, out = run(self.a, "a_1g", self.b, "a_80g", self.b, "a_1g", self.a, "a_80g")
        self.assertEqual(rc, 0, out)
        self.assertIn("over 4 seeds", out)
        self.assertIn("A/B:1: -9, A/B:2: -8, B/A:1: 14, B/A:2: 15", out)
        self.assertIn("mean 3, sd 13.29, 95 % interval [-18.15, 24.15]: unresolved", out)
        rc, out = run(self.a, "a_1g", self.b, "a_80g", self.a, "a_1g", self.b, "a_80g")
        self.assertNotEqual(rc, 0)
        self.assertIn("named twice", out)

    def test_a_sweep_named_twice_is_refused(self):
        rc, out = run("--within", "a_1g", "a_80g", self.a, self.a)
        self.assertNotEqual(rc, 0)
        self.assertIn("named twice", out)

    def test_plan_gives_the_hand_worked_counts(self):
        rc, out = run("--within", "a_1g", "a_80g", self.a, self.b, "--plan", "2,2.63")
        self.assertEqual(rc, 0, out)
        # (t975 + t80) sd / sqrt(n): n = 7 gives 2.004 > 2, n = 8 gives 1.823; n = 5 gives 2.629
        self.assertIn("a true trend of 2 is resolved with 80 % probability by 8 paired beds", out)
        self.assertIn("a true trend of 2.63 is resolved with 80 % probability by 5 paired beds", out)
        self.assertIn("five paired beds resolve, with 80 % probability, a true trend of 2.63 or more", out)

    def test_bad_plans_are_refused_in_one_line(self):
        for bad in ("0", "-1", "x", "inf", "1,,2"):
            rc, out = run("--within", "a_1g", "a_80g", self.a, "--plan", bad)
            self.assertNotEqual(rc, 0, bad)
            self.assertEqual(len(out.strip().splitlines()), 1, out)
            self.assertIn("--plan", out)
        rc, out = run("--within", "a_1g", "a_80g", self.a, "--plan")
        self.assertNotEqual(rc, 0)

    def test_the_planned_count_has_the_power_it_claims(self):
        # Monte Carlo of the rule planned for: n normal pairs of mean 1 and sd 1, resolved when
        # the 95 % t interval excludes zero. The planned n must reach 80 % (to the simulation's
        # error, 0.3 %); one pair fewer must not. (The exact noncentral-t power is 0.803 at
        # n = 10 and 0.748 at n = 9.)
        n = paired.beds_needed(1.0, 1.0)
        self.assertEqual(n, 10)
        rng = random.Random(20261221)

        def power(m, trials=20000):
            hits = 0
            t975 = paired.T975[m - 2]
            for _ in range(trials):
                d = [rng.gauss(1.0, 1.0) for _ in range(m)]
                mean = sum(d) / m
                sd = math.sqrt(sum((x - mean) ** 2 for x in d) / (m - 1))
                hits += mean - t975 * sd / math.sqrt(m) > 0
            return hits / trials

        self.assertGreater(power(n), 0.79)
        self.assertLess(power(n - 1), 0.78)

    def test_more_pairs_than_the_table_get_their_interval(self):
        # 40 beds, differences 1..40: mean 20.5, sd sqrt(40 * 41 / 12) = 11.69; half-width
        # t(0.975, 39) sd / sqrt(40) with t(0.975, 39) = 2.0227 (tables): 3.739
        rows = [(k, "done", 100 + k, 100) for k in range(1, 41)]
        big = write_sweep(self.tmp.name, "C", rows)
        rc, out = run("--within", "a_1g", "a_80g", big)
        self.assertEqual(rc, 0, out)
        self.assertIn("over 40 beds", out)
        self.assertIn("mean 20.5, sd 11.69, 95 % interval [16.76, 24.24]: expected", out)

    def test_beyond_the_tables_the_t_quantiles(self):
        # the expansion continues the tables: t(0.975, 30) = 2.0423 and t(0.80, 30) = 0.8538
        # from the table; t(0.975, 31) = 2.0395, t(0.975, 100) = 1.9840, t(0.80, 100) = 0.8452
        self.assertAlmostEqual(paired.t_quantile(paired.Z975, 30), 2.0423, places=4)
        self.assertAlmostEqual(paired.t_quantile(paired.Z80, 30), 0.8538, places=4)
        self.assertAlmostEqual(paired.t_quantile(paired.Z975, 31), 2.0395, places=4)
        self.assertAlmostEqual(paired.t_quantile(paired.Z975, 100), 1.9840, places=4)
        self.assertAlmostEqual(paired.t_quantile(paired.Z80, 100), 0.8452, places=4)
        # sd 10, trend 1: ((t975 + t80) 10)^2 with t at ~786 dof: 787 pairs (the normal
        # quantiles alone would say 785)
        self.assertEqual(paired.beds_needed(10.0, 1.0), 787)


if __name__ == "__main__":
    unittest.main()
