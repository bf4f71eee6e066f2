"""Tests of xhmap_testing.grid_records."""
import unittest

from xhmap_testing.grid_records import compare_by_stamp, fields, probe_grids

PROBE = [
    "READY probe",
    "GRID n=1 stamp=5.000000001 occupied=4/4 free=3/3 size=80x80 outside=0",
    "CELLS stamp=5.000000001 resolution=0.1000 unknown=10 free=20 occupied=30",
    "TRACKS n=1 1:2.0:0.5",
    "GRID n=2 stamp=5.100000001 occupied=4/4 free=3/3 size=80x80 outside=0",
    "CELLS stamp=5.100000001 resolution=0.1000 unknown=11 free=20 occupied=29",
]


def client(stamp, unknown, occupied):
    return fields("GRID stamp=%s size=80x80 resolution=0.1000 unknown=%d free=20 occupied=%d"
                  % (stamp, unknown, occupied))


class GridRecordsTest(unittest.TestCase):
    def test_probe_grids_pair_grid_and_cells_lines(self):
        grids = probe_grids(PROBE)
        self.assertEqual([g["stamp"] for g in grids], ["5.000000001", "5.100000001"])
        self.assertEqual(grids[1]["unknown"], "11")
        self.assertEqual(grids[0]["size"], "80x80")

    def test_equal_grids_by_stamp(self):
        ok, said = compare_by_stamp([client("5.000000001", 10, 30), client("5.100000001", 11, 29),
                                     client("9.0", 1, 1)], probe_grids(PROBE), minimum=2)
        self.assertTrue(ok, said)
        self.assertIn("2 equal", said)

    def test_a_differing_grid_or_too_few_fail(self):
        ok, said = compare_by_stamp([client("5.000000001", 10, 31), client("5.100000001", 11, 29)],
                                    probe_grids(PROBE), minimum=2)
        self.assertFalse(ok)
        self.assertIn("differ", said)
        ok, _ = compare_by_stamp([client("5.000000001", 10, 30)], probe_grids(PROBE), minimum=2)
        self.assertFalse(ok)


if __name__ == "__main__":
    unittest.main()
