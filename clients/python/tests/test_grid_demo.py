"""Grids from xhmap-grid-demo (clients/grid_demo), received in Python and
compared cell by cell with what the demo computes for the stamp each grid
carries: a 120x100 grid at 0.05 m, free within a 60 degree field of view,
unknown outside it, two discs of 0.2 m radius occupied."""
import math
import re
import struct
import threading
import time
import unittest

import support
from xhmap_listener import Header, Listener, Time
from xhmap_testing.domains import random_domain

WIDTH, HEIGHT = 120, 100
FOV_HALF_ANGLE_RAD = 0.52
DISC_RADIUS_M = 0.2
# Cells this close to the field of view's edge or a disc's rim may go either
# way: the stamp holds the demo's time only to 1 ns and hypot/atan2 may
# differ in the last bit between C++ and Python.
BOUNDARY_MARGIN = 1e-6
GRIDS = 10


def f32(value):
    """'value' rounded to float32, as the demo's float constants are."""
    return struct.unpack("f", struct.pack("f", value))[0]


RESOLUTION_M = f32(0.05)
ORIGIN_Y_M = -f32(f32(HEIGHT * RESOLUTION_M) / 2)  # the demo computes it in float


def expected_cells(t):
    """Per cell the value the demo writes at time t [s], or None for a cell
    on a boundary (either value is right)."""
    ax, ay = 3.0, 1.2 * math.sin(0.5 * t)
    bx, by = 4.5 + 0.8 * math.sin(0.3 * t), -1.0
    cells = []
    for r in range(HEIGHT):
        y = (r + 0.5) * RESOLUTION_M + ORIGIN_Y_M
        for c in range(WIDTH):
            x = (c + 0.5) * RESOLUTION_M
            angle = abs(math.atan2(y, x))
            if abs(angle - FOV_HALF_ANGLE_RAD) < BOUNDARY_MARGIN:
                cells.append(None)
                continue
            if angle > FOV_HALF_ANGLE_RAD:
                cells.append(-1)
                continue
            d = min(math.hypot(x - ax, y - ay), math.hypot(x - bx, y - by))
            if abs(d - DISC_RADIUS_M) < BOUNDARY_MARGIN:
                cells.append(None)
            else:
                cells.append(100 if d < DISC_RADIUS_M else 0)
    return cells


def grid_mismatch(grid):
    """The first field of 'grid' that differs from the demo's, or ""."""
    checks = [
        ("header.frame_id", grid.header.frame_id, "base_link"),
        ("info.map_load_time", (grid.map_load_time.sec, grid.map_load_time.nanosec), (0, 0)),
        ("info.resolution", grid.resolution, RESOLUTION_M),
        ("info.width", grid.width, WIDTH),
        ("info.height", grid.height, HEIGHT),
        ("info.origin.position", grid.origin.position, (0.0, ORIGIN_Y_M, 0.0)),
        ("info.origin.orientation", grid.origin.orientation, (0.0, 0.0, 0.0, 1.0)),
        ("data.size", len(grid.data), WIDTH * HEIGHT),
    ]
    for name, got, expected in checks:
        if got != expected:
            return "%s: expected %r, got %r" % (name, expected, got)
    stamp = grid.header.stamp
    if not 0 <= stamp.nanosec < 1000000000:
        return "header.stamp.nanosec %d is not a time" % stamp.nanosec
    expected = expected_cells(stamp.sec + stamp.nanosec * 1e-9)
    if expected.count(None) > 20:
        return "the model leaves %d boundary cells open" % expected.count(None)
    for i, (got, want) in enumerate(zip(grid.data, expected)):
        if want is not None and got != want:
            return "data[%d] (row %d, column %d) at t=%s: expected %d, got %d" % (
                i, i // WIDTH, i % WIDTH, stamp, want, got)
    return ""


class GridDemoTest(support.LocalDdsTestCase):
    PATHS = {"demo_path": "XHMAP_GRID_DEMO"}

    def start_demo(self, domain):
        demo = support.start([self.demo_path, "--domain", domain, "--rate", 20])
        self.addCleanup(demo.stop)
        return demo

    def test_receives_grids_equal_to_what_the_demo_sends(self):
        domain = random_domain()
        demo = self.start_demo(domain)
        stamps = []
        with Listener("grid", domain_id=domain) as grids:
            self.assertEqual(grids.topic_name, "rt/obstacles/grid")
            for _ in range(GRIDS):
                grid = grids.take(timeout_s=20.0)
                self.assertIsNotNone(grid, "no grid within 20 s after %d\n%s"
                                     % (len(stamps), demo.describe()))
                self.assertEqual(grid_mismatch(grid), "")
                occupied = grid.counts().occupied
                self.assertGreater(occupied, 20, "a disc is always in view")
                stamps.append(grid.header.stamp.to_sec())
            self.assertGreaterEqual(grids.matched_writers, 1)
        self.assertEqual(stamps, sorted(stamps))
        self.assertEqual(len(set(stamps)), GRIDS, "each grid is a new one")
        self.assertGreater(stamps[-1] - stamps[0], 0.2, "the discs moved between grids")

    def test_the_check_fails_on_a_wrong_field(self):
        domain = random_domain()
        demo = self.start_demo(domain)
        with Listener("grid", domain_id=domain) as grids:
            grid = grids.take(timeout_s=20.0)
        self.assertIsNotNone(grid, demo.describe())
        self.assertEqual(grid_mismatch(grid), "")
        # A disc cell read as free, and the stamp read one second off.
        occupied = grid.data.index(100)
        grid.data[occupied] = 0
        self.assertRegex(grid_mismatch(grid), r"^data\[%d\] " % occupied)
        grid.data[occupied] = 100
        stamp = grid.header.stamp
        grid.header = Header(Time(stamp.sec + 1, stamp.nanosec), grid.header.frame_id)
        self.assertRegex(grid_mismatch(grid), r"^data\[")
        grid.width, grid.height = HEIGHT, WIDTH
        self.assertRegex(grid_mismatch(grid), r"^info\.width")

    def test_cli_prints_one_line_per_grid(self):
        domain = random_domain()
        demo = self.start_demo(domain)
        result = support.run_cli(["grid", "--count", 3, "--domain", domain, "--timeout", 20])
        self.assertEqual(result.returncode, 0, result.stderr + demo.describe())
        lines = result.stdout.splitlines()
        self.assertEqual(len(lines), 3, result.stdout)
        pattern = re.compile(
            r"^grid stamp=\d+\.\d{9} frame=base_link size=120x100 resolution=0\.050 "
            r"origin=\(0\.000,-2\.500\) occupied=(\d+) possible=0 free=(\d+) unknown=(\d+)$")
        for line in lines:
            m = pattern.match(line)
            self.assertIsNotNone(m, line)
            occupied, free, unknown = (int(v) for v in m.groups())
            self.assertGreater(occupied, 20, line)
            self.assertGreater(free, 2000, line)
            self.assertGreater(unknown, 2000, line)
            self.assertEqual(occupied + free + unknown, WIDTH * HEIGHT, line)

    def test_threads_take_from_shared_and_separate_listeners(self):
        domain = random_domain()
        demo = self.start_demo(domain)
        errors, stamps = [], {"shared": [], "own": []}

        def take(listener, key, count):
            try:
                for _ in range(count):
                    grid = listener.take(timeout_s=20.0)
                    if grid is None:
                        errors.append("%s: no grid within 20 s" % key)
                        return
                    mismatch = grid_mismatch(grid)
                    if mismatch:
                        errors.append("%s: %s" % (key, mismatch))
                    stamps[key].append(grid.header.stamp.to_sec())
            except Exception as e:  # reported below, with the thread's name
                errors.append("%s: %r" % (key, e))

        with Listener("grid", domain_id=domain) as shared, \
                Listener("grid", domain_id=domain) as own:
            threads = [threading.Thread(target=take, args=(shared, "shared", 5)),
                       threading.Thread(target=take, args=(shared, "shared", 5)),
                       threading.Thread(target=take, args=(own, "own", 5))]
            for t in threads:
                t.start()
            for t in threads:
                t.join(60)
            self.assertFalse(any(t.is_alive() for t in threads), "a take hangs")
        self.assertEqual(errors, [], demo.describe())
        # One reader hands each sample to one taker only.
        self.assertEqual(len(stamps["shared"]), 10)
        self.assertEqual(len(set(stamps["shared"])), 10)
        self.assertEqual(len(stamps["own"]), 5)

    def test_close_ends_an_iteration_waiting_in_another_thread(self):
        listener = Listener("grid", domain_id=random_domain())  # nobody publishes
        ended = threading.Event()

        def iterate():
            for _ in listener:
                pass
            ended.set()

        thread = threading.Thread(target=iterate)
        thread.start()
        time.sleep(0.5)
        listener.close()
        thread.join(5)
        self.assertTrue(ended.is_set(), "the iteration stops after close()")


if __name__ == "__main__":
    unittest.main()
