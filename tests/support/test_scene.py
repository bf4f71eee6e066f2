"""xhmap_testing.scene against the scene files it stands for: the same
obstacles, camera and tilt as the YAML the services read."""
import math
import os
import re
import unittest

from xhmap_testing import scene

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
STATIC_SCENES = ("tests/services/static_scene.yaml", "tests/services/rolled_scene.yaml")
CAMERA_SCENES = STATIC_SCENES + ("config/scenes/demo.yaml", "config/scenes/empty_floor.yaml")


def read(relative):
    with open(os.path.join(ROOT, relative)) as f:
        return re.sub(r"#.*", "", f.read())


def section(text, name):
    """The indented lines under top-level key 'name' ("" when there is none)."""
    found = re.search(r"^%s:\n((?:[ -].*\n?)*)" % name, text, re.M)
    return found.group(1) if found else ""


def number(text, key):
    """The value of the one 'key: number' line of 'text'."""
    found = re.findall(r"^\s*%s:\s*([-\d.eE]+)\s*$" % re.escape(key), text, re.M)
    if len(found) != 1:
        raise AssertionError("%d lines '%s: <number>'" % (len(found), key))
    return float(found[0])


def obstacles(text):
    """(centre, velocity) of each box, then each cylinder, of a scene file."""
    out = []
    for kind in ("boxes", "cylinders"):
        for item in re.split(r"^\s*- ", section(text, kind), flags=re.M)[1:]:
            centre = re.search(r"center_m: \[([-\d.]+), ([-\d.]+)\]", item)
            velocity = re.search(r"velocity_mps: \[([-\d.]+), ([-\d.]+)\]", item)
            out.append(((float(centre.group(1)), float(centre.group(2))),
                        (float(velocity.group(1)), float(velocity.group(2)))
                        if velocity else (0.0, 0.0)))
    return out


class SceneFilesTest(unittest.TestCase):
    def test_the_static_scenes_hold_the_obstacles_still(self):
        for path in STATIC_SCENES:
            self.assertEqual(obstacles(read(path)),
                             [(o.centre, (0.0, 0.0)) for o in scene.OBSTACLES], path)

    def test_the_demo_scene_starts_them_there_and_moves_two(self):
        self.assertEqual(obstacles(read("config/scenes/demo.yaml")),
                         [(o.centre, o.demo_velocity) for o in scene.OBSTACLES])
        self.assertEqual(sum(1 for o in scene.OBSTACLES if o.demo_velocity != (0.0, 0.0)), 2)
        self.assertEqual(obstacles(read("config/scenes/empty_floor.yaml")), [])

    def test_fronts_free_points_and_discs_make_sense(self):
        for o in scene.OBSTACLES:
            self.assertLess(o.front[0], o.centre[0], "%s: the front faces the camera" % o.name)
            self.assertLess(math.dist(o.front, o.centre), o.radius)
            for point in scene.FREE_POINTS:
                self.assertGreater(math.dist(point, o.centre), o.radius, (o.name, point))
        self.assertEqual(scene.discs()[0], (2.2, 0.5, 0.45))

    def test_every_scene_has_the_camera_of_the_floor_line(self):
        for path in CAMERA_SCENES:
            camera, mounting = section(read(path), "camera"), section(read(path), "mounting")
            self.assertEqual(number(camera, "focal_px"), scene.FOCAL_PX, path)
            self.assertEqual(number(camera, "baseline_m"), scene.BASELINE_M, path)
            self.assertEqual(number(camera, "cy_px"), scene.CY_PX, path)
            self.assertEqual(number(mounting, "height_m"), scene.HEIGHT_M, path)
            self.assertEqual(number(mounting, "pitch_rad"), scene.PITCH_RAD, path)
        rolled = section(read("tests/services/rolled_scene.yaml"), "mounting")
        self.assertEqual(number(rolled, "roll_deg"), scene.ROLLED_SCENE_ROLL_DEG)
        level = section(read("tests/services/static_scene.yaml"), "mounting")
        self.assertEqual(number(level, "roll_rad"), 0.0)

    def test_the_floor_line_is_the_shipped_calibration(self):
        text = read("config/floor_calibration.yaml")
        self.assertEqual(number(text, "reference_disparity_px"),
                         scene.FLOOR_REFERENCE_DISPARITY_PX)
        self.assertAlmostEqual(number(text, "base_row_px"), scene.FLOOR_BASE_ROW_PX, places=6)
        self.assertAlmostEqual(number(text, "increment_rows_per_px"),
                               scene.FLOOR_INCREMENT_ROWS_PER_PX, places=6)
        self.assertAlmostEqual(scene.floor_row_px(10) - scene.floor_row_px(9),
                               scene.FLOOR_INCREMENT_ROWS_PER_PX, places=9)

    def test_the_test_configurations_use_these_scenes_and_tilts(self):
        self.assertIn("file: static_scene.yaml", read("tests/services/camera.yaml"))
        self.assertIn("file: rolled_scene.yaml", read("tests/services/camera_rolled.yaml"))
        for path, roll in (("tests/services/tilt.yaml", 0.0),
                           ("tests/services/tilt_rolled.yaml", scene.ROLLED_SCENE_ROLL_DEG)):
            text = read(path)
            tilt = re.search(r"roll: \{offset_deg: ([-\d.]+).*\n\s*pitch: \{offset_deg: ([-\d.]+)",
                             text)
            self.assertEqual((float(tilt.group(1)), float(tilt.group(2))),
                             (roll, scene.TILT_PITCH_DEG), path)
        self.assertAlmostEqual(math.radians(scene.TILT_PITCH_DEG), scene.PITCH_RAD, places=5)


if __name__ == "__main__":
    unittest.main()
