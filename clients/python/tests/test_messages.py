"""The Python side without DDS: message helpers, topic names, the line
formats and the command line's argument errors."""
import math
import os
import re
import unittest
from array import array

import support
from xhmap_listener import Header, Imu, Listener, OccupancyGrid, Pose, Time, cli, resolve_topic
from xhmap_listener import messages
from xhmap_listener.messages import (DiagnosticArray, DiagnosticStatus, KeyValue, Obstacle,
                                     ObstacleArray)

PRECISION = 1e-12


def small_grid(yaw_rad=0.0):
    # 3 columns x 2 rows at 0.5 m, origin corner at (1, 2).
    q = (0.0, 0.0, math.sin(yaw_rad / 2), math.cos(yaw_rad / 2))
    return OccupancyGrid(header=Header(Time(12, 5), "base_link"), map_load_time=Time(),
                         resolution=0.5, width=3, height=2, origin=Pose((1.0, 2.0, 0.0), q),
                         data=array("b", [-1, 0, 1, 49, 50, 100]))


class OccupancyGridTest(unittest.TestCase):
    def test_counts_split_cells_at_the_threshold(self):
        g = small_grid()
        self.assertEqual(g.counts(), (2, 2, 1, 1))
        self.assertEqual(g.counts(threshold=1), (4, 0, 1, 1))
        self.assertEqual(g.counts(threshold=101), (0, 4, 1, 1))

    def test_cells_are_row_major_from_the_origin(self):
        g = small_grid()
        self.assertEqual(g.cell(0, 0), -1)
        self.assertEqual(g.cell(0, 2), 1)
        self.assertEqual(g.cell(1, 0), 49)
        self.assertEqual(g.cell(1, 2), 100)
        with self.assertRaises(IndexError):
            g.cell(2, 0)

    def test_points_map_to_cells_through_the_origin(self):
        g = small_grid()
        self.assertEqual(g.cell_index(1.1, 2.1), (0, 0))
        self.assertEqual(g.cell_index(2.4, 2.9), (1, 2))
        self.assertEqual(g.value_at(2.4, 2.9), 100)
        self.assertIsNone(g.cell_index(0.9, 2.1))
        self.assertIsNone(g.cell_index(2.6, 2.1))
        # Rotated a quarter turn: the grid's x axis is the frame's y axis.
        r = small_grid(yaw_rad=math.pi / 2)
        self.assertEqual(r.cell_index(0.9, 3.1), (0, 2))
        self.assertIsNone(r.cell_index(1.1, 3.1))

    def test_consistency_is_nav2s_rule(self):
        g = small_grid()
        self.assertTrue(g.is_consistent())
        g.data.append(0)
        self.assertFalse(g.is_consistent())

    def test_to_numpy_reshapes_or_says_numpy_is_missing(self):
        g = small_grid()
        try:
            import numpy  # noqa: F401
        except ImportError:
            with self.assertRaisesRegex(ImportError, "needs numpy"):
                g.to_numpy()
            return
        a = g.to_numpy()
        self.assertEqual(a.shape, (2, 3))
        self.assertEqual(str(a.dtype), "int8")
        self.assertEqual(int(a[1, 2]), 100)


class CellValuesTest(unittest.TestCase):
    def test_same_values_as_the_cpp_definition(self):
        # Python cannot include services/common/grid/cell_values.h: its
        # copies are checked against it instead.
        path = os.path.join(os.environ.get("XHMAP_SOURCE_DIR", "../../.."),
                            "services/common/grid/cell_values.h")
        with open(path, encoding="utf-8") as f:
            header = f.read()

        def value(name):
            m = re.search(r"\b%s = (-?\d+);" % name, header)
            self.assertIsNotNone(m, name)
            return int(m.group(1))

        self.assertEqual(messages.UNKNOWN, value("kOccupancyUnknown"))
        self.assertEqual(messages.FREE, value("kOccupancyFree"))
        self.assertEqual(messages.OCCUPIED_THRESHOLD, value("kOccupancyShownOccupiedMin"))


class ImuTest(unittest.TestCase):
    def imu(self, q):
        zeros = (0.0,) * 9
        return Imu(Header(), q, zeros, (0.0,) * 3, zeros, (0.0,) * 3, zeros)

    def test_roll_pitch_of_a_pitched_quaternion(self):
        pitch = 0.1
        roll, got = self.imu((0.0, math.sin(pitch / 2), 0.0, math.cos(pitch / 2))).roll_pitch()
        self.assertAlmostEqual(roll, 0.0, delta=PRECISION)
        self.assertAlmostEqual(got, pitch, delta=PRECISION)

    def test_roll_pitch_normalises_and_refuses_zero(self):
        roll, pitch = self.imu((2 * math.sin(0.15), 0.0, 0.0, 2 * math.cos(0.15))).roll_pitch()
        self.assertAlmostEqual(roll, 0.3, delta=PRECISION)
        self.assertAlmostEqual(pitch, 0.0, delta=PRECISION)
        with self.assertRaises(ValueError):
            self.imu((0.0, 0.0, 0.0, 0.0)).roll_pitch()


class TopicTest(unittest.TestCase):
    def test_short_ros_and_dds_names(self):
        self.assertEqual(resolve_topic("grid")[0].ros_name, "obstacles/grid")
        self.assertEqual(resolve_topic("grid")[1], None)
        self.assertEqual(resolve_topic("rt/obstacles/tracks")[0].short, "tracks")
        self.assertEqual(resolve_topic("rt/obstacles/tracks")[1], "")
        self.assertEqual(resolve_topic("/robot1/tilt/imu")[0].short, "imu")
        self.assertEqual(resolve_topic("/robot1/tilt/imu")[1], "robot1")
        self.assertEqual(resolve_topic("rt/a/b/diagnostics")[1], "a/b")
        with self.assertRaisesRegex(ValueError, "unknown topic"):
            resolve_topic("rt/stereo/disparity")

    def test_bad_arguments_are_refused_before_any_dds(self):
        with self.assertRaisesRegex(ValueError, "domain_id"):
            Listener("grid", domain_id=233)
        with self.assertRaisesRegex(ValueError, "domain_id"):
            Listener("grid", domain_id=-1)
        with self.assertRaisesRegex(ValueError, "namespace"):
            Listener("rt/robot1/obstacles/grid", namespace="robot2")


class FormatTest(unittest.TestCase):
    def test_grid_line(self):
        self.assertEqual(cli.format_grid(small_grid()),
                         "grid stamp=12.000000005 frame=base_link size=3x2 resolution=0.500 "
                         "origin=(1.000,2.000) occupied=2 possible=2 free=1 unknown=1")
        g = small_grid()
        g.data.pop()
        self.assertTrue(cli.format_grid(g).endswith(" cells=5(!=3x2)"))

    def test_tracks_line(self):
        o = Obstacle(7, (2.05, 0.5, 0.0), (0.0,) * 9, (0.0,) * 3, (0.0,) * 9, (0.3, 0.4, 0.0), 3,
                     1.5)
        line = cli.format_tracks(ObstacleArray(Header(Time(1, 2), "base_link"), [o]))
        self.assertEqual(line, "tracks stamp=1.000000002 frame=base_link n=1 7:(2.050,0.500)")

    def test_diagnostics_line(self):
        s = DiagnosticStatus(1, "xhmap_tilt", "no samples", "tilt/simulated",
                             [KeyValue("rate_hz", "50"), KeyValue("tilt", "stale: calibrated")])
        line = cli.format_diagnostics(DiagnosticArray(Header(Time(3, 0)), [s]))
        self.assertEqual(line, "diagnostics stamp=3.000000000 n=1 xhmap_tilt WARN 'no samples' "
                               "rate_hz=50 tilt=stale:_calibrated")

    def test_imu_line(self):
        pitch = math.radians(5.0)
        zeros = (0.0,) * 9
        q = (0.0, math.sin(pitch / 2), 0.0, math.cos(pitch / 2))
        m = Imu(Header(Time(4, 0), "base_link"), q, zeros, (0.0,) * 3, zeros,
                (-0.855, 0.0, 9.77), zeros)
        self.assertEqual(cli.format_imu(m),
                         "imu stamp=4.000000000 frame=base_link roll=0.000deg pitch=5.000deg "
                         "accel=(-0.855,0.000,9.770)")


class CommandLineTest(unittest.TestCase):
    def test_bad_arguments_exit_with_status_2(self):
        for args in (["nothing"], ["grid", "--count", "0"], ["grid", "--domain", "300"],
                     ["grid", "--timeout", "-1"], []):
            result = support.run_cli(args)
            self.assertEqual(result.returncode, 2, (args, result.stderr))
            self.assertIn("usage:", result.stderr)

    def test_help_exits_with_status_0(self):
        result = support.run_cli(["--help"])
        self.assertEqual(result.returncode, 0)
        self.assertIn("grid", result.stdout)


if __name__ == "__main__":
    unittest.main()
