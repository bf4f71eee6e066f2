"""The three services (camera on the static test scene, tilt simulated at
pitch 0.1 rad, obstacles) started as the service tests start them
(xhmap_testing.services), and Python listeners on all four topics: tracks sit on the scene's
obstacles, the grid marks them occupied and the floor free, diagnostics come
from each service with its own keys, and the IMU carries the configured
pitch and the tilt service's conventions."""
import math
import os
import time
import unittest

import support
from xhmap_listener import Listener
from xhmap_listener.messages import OCCUPIED_THRESHOLD
from xhmap_testing import nav2, scene
from xhmap_testing.domains import random_domain
from xhmap_testing.services import Services, dds_env

SOURCE_DIR = support.required_path("XHMAP_SOURCE_DIR")

DEADLINE_S = 60.0
# tests/services/tilt.yaml: roll 0, pitch 5.7296 deg, 0.05 deg noise.
PITCH_RAD = math.radians(scene.TILT_PITCH_DEG)
ANGLE_TOLERANCE_RAD = 0.01
STANDARD_GRAVITY_MPS2 = 9.80665
ACCEL_TOLERANCE_MPS2 = 0.1
UNKNOWN_YAW_VARIANCE = 1e6  # services/tilt/tilt_conversions.h
GRID_CELLS = (80, 80)  # config/pipeline.yaml
SERVICES = {"xhmap_camera", "xhmap_tilt", "xhmap_obstacles"}


def near_each_obstacle(array):
    """Per obstacle of the scene, the track of 'array' within the tolerance
    of its front, or None."""
    found = []
    for o in scene.OBSTACLES:
        fx, fy = o.front
        near = [t for t in array.obstacles
                if math.hypot(t.position[0] - fx, t.position[1] - fy) < scene.TRACK_TOLERANCE_M]
        found.append(near[0] if near else None)
    return found


def disc_values(grid, obstacle):
    """The values of the cells under points of 'obstacle's disc, on a
    half-cell lattice."""
    (cx, cy), r = obstacle.centre, obstacle.radius
    step = grid.resolution / 2
    offsets = [i * step - r for i in range(int(2 * r / step) + 1)]
    return [grid.value_at(cx + dx, cy + dy)
            for dx in offsets for dy in offsets if dx * dx + dy * dy <= r * r]


def grid_marks_scene(grid):
    """True when every obstacle disc holds an occupied cell and every floor
    point is free (what xhmap_service_probe checks)."""
    for o in scene.OBSTACLES:
        if not any((v if v is not None else -1) >= OCCUPIED_THRESHOLD
                   for v in disc_values(grid, o)):
            return False
    return all(grid.value_at(x, y) == 0 for x, y in scene.FREE_POINTS)


class ServicesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        support.keep_dds_local()
        cls.domain = random_domain()
        cls.services = Services(support.required_path("XHMAP_BUILD_DIR"),
                                os.path.join(SOURCE_DIR, "tests", "services"), cls.domain,
                                dds_env(support.required_path("XHMAP_QOS_PROFILES_FILE")))
        cls.listeners = {name: Listener(name, domain_id=cls.domain)
                         for name in ("grid", "tracks", "diagnostics", "imu")}
        cls.received = {name: [] for name in cls.listeners}
        try:
            for name in ("tilt", "obstacles", "camera"):
                cls.services.start(name)
            start = time.monotonic()
            cls.collect()
            print("collected for %.1f s: %s" % (
                time.monotonic() - start,
                ", ".join("%s %d" % (n, len(m)) for n, m in cls.received.items())))
        except BaseException:
            cls.tearDownClass()
            raise

    @classmethod
    def tearDownClass(cls):
        for listener in cls.listeners.values():
            listener.close()
        cls.services.stop_all()

    @classmethod
    def done(cls):
        r = cls.received
        return (len(r["imu"]) >= 20
                and SERVICES <= {s.name for d in r["diagnostics"] for s in d.status}
                and sum(1 for g in r["grid"] if grid_marks_scene(g)) >= 3
                and sum(1 for t in r["tracks"] if all(near_each_obstacle(t))) >= 3)

    @classmethod
    def collect(cls):
        """Takes from every listener until done() or the deadline."""
        deadline = time.monotonic() + DEADLINE_S
        while time.monotonic() < deadline and not cls.done():
            for name, listener in cls.listeners.items():
                while True:
                    message = listener.take(timeout_s=0.02)
                    if message is None:
                        break
                    cls.received[name].append(message)

    def context(self):
        counts = ", ".join("%s %d" % (n, len(m)) for n, m in self.received.items())
        procs = "\n".join("--- %s: %s\n%s" % (p.name, " ".join(p.argv),
                                              "\n".join(p.lines()[-20:]))
                          for p in self.services.procs)
        return "received: %s\n%s" % (counts, procs)

    def test_tracks_sit_on_the_scene_obstacles(self):
        good = [t for t in self.received["tracks"] if all(near_each_obstacle(t))]
        self.assertGreaterEqual(len(good), 3, self.context())
        for array in good:
            self.assertEqual(array.header.frame_id, "base_link")
            ids = [t.id for t in array.obstacles]
            self.assertEqual(len(ids), len(set(ids)), "ids are unique in one message")
            for t in near_each_obstacle(array):
                self.assertEqual(t.position[2], 0.0)
                self.assertGreaterEqual(t.detection_count, 1)
                self.assertGreaterEqual(t.age, 0.0)
                c = t.position_covariance
                self.assertGreater(c[0], 0.0)
                self.assertGreater(c[4], 0.0)
                self.assertAlmostEqual(c[1], c[3], delta=1e-9 * (abs(c[0]) + abs(c[4])),
                                       msg="x-y covariance is symmetric")
                self.assertEqual(c[8], -1.0, "z variance is unknown")
                self.assertEqual(t.velocity_covariance[8], -1.0)
                self.assertTrue(all(math.isfinite(v) for v in t.velocity))
        # The same obstacle keeps its id across the last good messages.
        last = [tuple(t.id for t in near_each_obstacle(a)) for a in good[-3:]]
        self.assertEqual(len(set(last)), 1, last)

    def test_grid_marks_obstacles_occupied_and_floor_free(self):
        grids = self.received["grid"]
        self.assertGreaterEqual(sum(1 for g in grids if grid_marks_scene(g)), 3, self.context())
        for g in grids:
            self.assertEqual((g.width, g.height), GRID_CELLS)
            self.assertTrue(g.is_consistent())
            self.assertEqual(g.header.frame_id, "base_link")
            self.assertAlmostEqual(g.resolution, 0.1, delta=1e-7)
            self.assertEqual(g.origin.position, (0.0, -4.0, 0.0))
            self.assertEqual(g.origin.orientation, (0.0, 0.0, 0.0, 1.0))
            self.assertTrue(all(v == -1 or 0 <= v <= 100 for v in g.data))

    def test_nav2_static_layer_reads_every_obstacle_cell_as_lethal(self):
        """Nav2's static layer with its default parameters on the live
        grids: each obstacle cell is lethal, each scene obstacle has lethal
        cells, the floor points are free space."""
        good = [g for g in self.received["grid"] if grid_marks_scene(g)]
        self.assertGreaterEqual(len(good), 3, self.context())
        for g in good:
            obstacle_cells = [v for v in g.data if v > 0]
            self.assertTrue(obstacle_cells)
            costs = {v: nav2.interpret_value(v) for v in set(obstacle_cells)}
            self.assertEqual({v for v, c in costs.items() if c != nav2.LETHAL_OBSTACLE}, set(),
                             "cell values Nav2 does not read as lethal")
            for o in scene.OBSTACLES:
                self.assertIn(nav2.LETHAL_OBSTACLE,
                              [nav2.interpret_value(v) for v in disc_values(g, o)
                               if v is not None], "obstacle at %s" % (o.centre,))
            for x, y in scene.FREE_POINTS:
                self.assertEqual(nav2.interpret_value(g.value_at(x, y)), nav2.FREE_SPACE)

    def test_diagnostics_come_from_each_service(self):
        statuses = {}
        for array in self.received["diagnostics"]:
            for s in array.status:
                statuses.setdefault(s.name, []).append(s)
        self.assertTrue(SERVICES <= set(statuses), self.context())
        hardware = {"xhmap_tilt": "tilt/simulated", "xhmap_obstacles": "obstacles"}
        for name, expected in hardware.items():
            self.assertEqual({s.hardware_id for s in statuses[name]}, {expected})
        for name in SERVICES:
            for s in statuses[name]:
                self.assertIn(s.level, (0, 1, 2, 3))
                self.assertIn("rate_hz", s.as_dict(), name)
                self.assertTrue(s.message)
        self.assertIn(statuses["xhmap_obstacles"][-1].as_dict()["tilt"],
                      ("live", "stale: using calibrated tilt"))
        reporting = [s.as_dict() for s in statuses["xhmap_tilt"]
                     if int(s.as_dict()["published"]) > 0]
        self.assertTrue(reporting, "the tilt service reports published samples")
        self.assertAlmostEqual(float(reporting[-1]["pitch_deg"]), math.degrees(PITCH_RAD),
                               delta=math.degrees(ANGLE_TOLERANCE_RAD))

    def test_imu_carries_the_configured_tilt(self):
        samples = self.received["imu"]
        self.assertGreaterEqual(len(samples), 20, self.context())
        now = time.time()
        for m in samples:
            # tests/services/tilt.yaml's frame_id.
            self.assertEqual(m.header.frame_id, "test_imu_link")
            self.assertLess(abs(m.header.stamp.to_sec() - now), 120.0, "a wall-clock stamp")
            self.assertAlmostEqual(math.sqrt(sum(q * q for q in m.orientation)), 1.0, delta=1e-9)
            roll, pitch = m.roll_pitch()
            self.assertAlmostEqual(roll, 0.0, delta=ANGLE_TOLERANCE_RAD)
            self.assertAlmostEqual(pitch, PITCH_RAD, delta=ANGLE_TOLERANCE_RAD)
            x, y, z, w = m.orientation
            yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
            self.assertAlmostEqual(yaw, 0.0, delta=1e-9, msg="yaw 0")
            self.assertEqual(m.orientation_covariance[8], UNKNOWN_YAW_VARIANCE)
            # The simulated source reports the rates of its (still) motion.
            self.assertEqual(m.angular_velocity_covariance[0], 0.0, "an angular velocity")
            for rate in m.angular_velocity:
                self.assertAlmostEqual(rate, 0.0, delta=1e-9)
            ax, ay, az = m.linear_acceleration
            self.assertAlmostEqual(ax, -STANDARD_GRAVITY_MPS2 * math.sin(PITCH_RAD),
                                   delta=ACCEL_TOLERANCE_MPS2)
            self.assertAlmostEqual(ay, 0.0, delta=ACCEL_TOLERANCE_MPS2)
            self.assertAlmostEqual(az, STANDARD_GRAVITY_MPS2 * math.cos(PITCH_RAD),
                                   delta=ACCEL_TOLERANCE_MPS2)
        stamps = [m.header.stamp.to_sec() for m in samples]
        self.assertEqual(stamps, sorted(stamps))


if __name__ == "__main__":
    unittest.main()
