"""Ground truth of the synthetic scenes the service tests run, in base_link
[m] (x forward, y left, origin on the floor below the camera).

tests/services/static_scene.yaml and rolled_scene.yaml hold the obstacles
of config/scenes/demo.yaml standing still; demo.yaml (the compose
deployment's scene) starts them at the same places, two of them moving.
config/scenes/empty_floor.yaml is the same camera over the floor alone.
test_scene.py checks these numbers against those files.
"""
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Obstacle:
    name: str
    centre: tuple  # footprint centre (x, y) [m]
    radius: float  # a disc around the centre that must hold an occupied cell [m]
    front: tuple  # the visible front, where a track sits (x, y) [m]
    demo_velocity: tuple  # velocity in config/scenes/demo.yaml (vx, vy) [m/s]


OBSTACLES = (
    Obstacle("crate (box, turned 20 deg)", (2.2, 0.5), 0.45, (2.05, 0.5), (0.0, 0.0)),
    Obstacle("box", (3.2, -1.5), 0.45, (3.1, -1.5), (0.0, 0.1)),
    Obstacle("bin (cylinder)", (4.5, -0.3), 0.4, (4.35, -0.3), (0.0, 0.0)),
    Obstacle("cylinder", (5.8, 2.0), 0.45, (5.6, 2.0), (-0.1, 0.0)),
)
# Floor points in front of the obstacles that must be free [m].
FREE_POINTS = ((1.8, 0.0), (3.0, -0.3), (2.6, -1.5))
# How far a track may sit from an obstacle's front [m].
TRACK_TOLERANCE_M = 0.4

# Roll of the camera in tests/services/rolled_scene.yaml [deg]; the others are level.
ROLLED_SCENE_ROLL_DEG = 4.0

# The camera of every scene here.
FOCAL_PX = 486.0
BASELINE_M = 0.12
CY_PX = 239.5
HEIGHT_M = 0.6
PITCH_RAD = 0.1  # nose down


def discs():
    """(x, y, radius) of every obstacle, as the probe takes them."""
    return [o.centre + (o.radius,) for o in OBSTACLES]


def floor_row_px(disparity_px):
    """Image row of the flat floor at 'disparity_px' [px]:
    v = cy - f tan(pitch) + d h / (B cos(pitch))."""
    return (CY_PX - FOCAL_PX * math.tan(PITCH_RAD)
            + disparity_px * HEIGHT_M / (BASELINE_M * math.cos(PITCH_RAD)))


# The floor line as a floor band stores it: row at the reference disparity
# 9 px, and rows per pixel of disparity.
FLOOR_REFERENCE_DISPARITY_PX = 9.0
FLOOR_BASE_ROW_PX = floor_row_px(FLOOR_REFERENCE_DISPARITY_PX)
FLOOR_INCREMENT_ROWS_PER_PX = HEIGHT_M / (BASELINE_M * math.cos(PITCH_RAD))

# Pitch the simulated tilt services of tests/services/tilt.yaml and
# tilt_rolled.yaml report: the scene camera's, rounded [deg].
TILT_PITCH_DEG = 5.7296
