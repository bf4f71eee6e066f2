"""benchmarks/run_all.py's figures: the fastest repetition of a Google
Benchmark report, ratios and 'met' on both sides of a target, and the
lines of the probes it reads."""
import json
import os
import re
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "benchmarks"))
import run_all  # noqa: E402


def report(*runs):
    return json.dumps({"benchmarks": [
        {"run_name": name, "run_type": kind, "cpu_time": cpu, "real_time": real,
         "time_unit": unit} for name, kind, cpu, real, unit in runs]})


class FastestTest(unittest.TestCase):
    def test_the_fastest_iteration_run_in_microseconds(self):
        text = report(("BM_A/F32/min_time:0.050/repeats:7", "iteration", 120.0, 130.0, "us"),
                      ("BM_A/F32/min_time:0.050/repeats:7", "iteration", 110.0, 150.0, "us"),
                      ("BM_A/F32/min_time:0.050/repeats:7", "aggregate", 1.0, 1.0, "us"),
                      ("BM_B", "iteration", 2500.0, 2600.0, "ns"),
                      ("BM_C/real_time", "iteration", 1.0, 20.0, "ms"))
        best = run_all.fastest_us(text)
        self.assertEqual(best, {"BM_A/F32": 110.0, "BM_B": 2.5, "BM_C": 1000.0})
        self.assertEqual(run_all.fastest_us(text, "real_time")["BM_A/F32"], 130.0)

    def test_median_and_spread_over_processes(self):
        value, spread = run_all.summary([3.0, 1.0, 2.0])
        self.assertEqual(value, 2.0)
        self.assertEqual(spread, "3 runs 1-3")
        self.assertEqual(run_all.summary([]), (None, ""))


class TableTest(unittest.TestCase):
    def test_an_upper_bound_is_met_at_and_below_it(self):
        t = run_all.Table()
        t.add("g", "inside", 99.9, "us", 100.0)
        t.add("g", "at", 100.0, "us", 100.0)
        t.add("g", "outside", 100.1, "us", 100.0)
        self.assertEqual([r["met"] for r in t.rows], [True, True, False])
        self.assertAlmostEqual(t.rows[2]["ratio"], 1.001)

    def test_a_lower_bound_is_met_at_and_above_it(self):
        t = run_all.Table()
        t.add("g", "inside", 60.1, "1/s", 60.0, bound="min")
        t.add("g", "outside", 59.9, "1/s", 60.0, bound="min")
        self.assertEqual([r["met"] for r in t.rows], [True, False])
        self.assertAlmostEqual(t.rows[1]["ratio"], 60.0 / 59.9)

    def test_no_figure_or_no_target_is_neither_met_nor_missed(self):
        t = run_all.Table()
        t.add("g", "no figure", None, "us", 100.0)
        t.add("g", "no target", 5.0, "us")
        self.assertEqual([r["met"] for r in t.rows], [None, None])
        md = t.markdown("# h")
        self.assertIn("| g | no figure | not measured | <= 100 us |", md)
        self.assertIn("| g | no target | 5 us |", md)


class ProbeLinesTest(unittest.TestCase):
    def test_the_transport_probes_total_line(self):
        line = "write() began -> taken              median   1.309 ms  p99   1.963 ms  =   34.9 memcpy  (300)"
        m = re.search(run_all.TRANSPORT_TOTAL, line, re.M)
        self.assertIsNotNone(m)
        self.assertEqual((m.group(1), m.group(2)), ("1.309", "1.963"))
        self.assertIsNone(re.search(run_all.TRANSPORT_TOTAL, "write() began -> reader awake   "
                                    "median   1.0 ms  p99   2.0 ms", re.M))

    def test_the_camera_rate_line(self):
        line = ("camera at full rate: 41.3 grids/s at the viewer, 42.0 disparity frames/s "
                "(target >= 60 grids/s)")
        m = re.search(run_all.CAMERA_RATE, line, re.M)
        self.assertIsNotNone(m)
        self.assertEqual((m.group(1), m.group(2)), ("41.3", "42.0"))
        self.assertIsNone(re.search(run_all.CAMERA_RATE, "camera at full rate: no figure", re.M))


if __name__ == "__main__":
    unittest.main()
