"""The deterministic grid of tests/interop/interop_pattern.h, published by
xhmap_fastdds_peer send-grid, received by a Python listener that joins after
the last write (transient local) and checked field by field: every header
and map field and every cell, which cycles through -1..100."""
import unittest

import support
from xhmap_listener import Listener
from xhmap_testing.domains import random_domain

# tests/interop/interop_pattern.h
STAMP = (1234, 567890)
FRAME_ID = "base_link"
LOAD_TIME = (1200, 1)
RESOLUTION_M = 0.05000000074505806  # 0.05f
WIDTH, HEIGHT = 37, 23
ORIGIN_POSITION = (-0.5, -0.6, 0.0)
ORIGIN_ORIENTATION = (0.0, 0.0, 0.0, 1.0)
CELLS = WIDTH * HEIGHT


def pattern_value(i):
    return (i * 7) % 102 - 1


def grid_mismatch(grid):
    """The first field that differs from the pattern, or ""."""
    checks = [
        ("header.stamp", (grid.header.stamp.sec, grid.header.stamp.nanosec), STAMP),
        ("header.frame_id", grid.header.frame_id, FRAME_ID),
        ("info.map_load_time", (grid.map_load_time.sec, grid.map_load_time.nanosec), LOAD_TIME),
        ("info.resolution", grid.resolution, RESOLUTION_M),
        ("info.width", grid.width, WIDTH),
        ("info.height", grid.height, HEIGHT),
        ("info.origin.position", grid.origin.position, ORIGIN_POSITION),
        ("info.origin.orientation", grid.origin.orientation, ORIGIN_ORIENTATION),
        ("data.size", len(grid.data), CELLS),
    ]
    for name, got, expected in checks:
        if got != expected:
            return "%s: expected %r, got %r" % (name, expected, got)
    for i, got in enumerate(grid.data):
        if got != pattern_value(i):
            return "data[%d]: expected %d, got %d" % (i, pattern_value(i), got)
    return ""


class GridPeerTest(support.LocalDdsTestCase):
    PATHS = {"peer_path": "XHMAP_FASTDDS_PEER", "profiles": "XHMAP_QOS_PROFILES_FILE"}

    def receive_late(self, *peer_options):
        """Starts the peer, waits for its last write, then subscribes."""
        domain = random_domain()
        peer = support.start([self.peer_path, "send-grid", "--domain", domain, "--topic",
                                "rt/obstacles/grid", "--count", 5, "--linger", 8]
                               + list(peer_options))
        self.addCleanup(peer.stop)
        self.assertIsNotNone(peer.wait_for("^WROTE ", 20), peer.describe())
        with Listener("rt/obstacles/grid", domain_id=domain,
                      profiles_file=self.profiles) as grids:
            grid = grids.take(timeout_s=15.0)
            self.assertIsNotNone(grid, "no grid from a late join\n" + peer.describe())
            # Keep last 1: the five writes leave exactly one grid to read.
            self.assertIsNone(grids.take(timeout_s=0.5))
        self.assertEqual(peer.wait(15), 0, peer.describe())
        return grid

    def test_late_joiner_receives_the_exact_grid(self):
        grid = self.receive_late()
        self.assertEqual(grid_mismatch(grid), "")
        self.assertEqual(grid.counts(), (sum(1 for i in range(CELLS) if pattern_value(i) >= 50),
                                         sum(1 for i in range(CELLS) if 0 < pattern_value(i) < 50),
                                         sum(1 for i in range(CELLS) if pattern_value(i) == 0),
                                         sum(1 for i in range(CELLS) if pattern_value(i) < 0)))
        self.assertEqual(grid.cell(1, 0), pattern_value(WIDTH))
        self.assertEqual(grid.value_at(-0.5 + 0.05 * 2.5, -0.6 + 0.05 * 1.5),
                         pattern_value(WIDTH + 2))

    def test_a_spoiled_cell_is_caught(self):
        # The peer flips bit 0 of cell CELLS / 2 before sending.
        grid = self.receive_late("--corrupt", "data")
        self.assertEqual(grid_mismatch(grid), "data[%d]: expected %d, got %d"
                         % (CELLS // 2, pattern_value(CELLS // 2), pattern_value(CELLS // 2) ^ 1))


if __name__ == "__main__":
    unittest.main()
