"""The xhmap topics as plain Python objects (ROS 2 field names and units).

Lengths are in metres, angles in radians, quaternions are (x, y, z, w) and
covariances are row-major 3x3 tuples of 9 floats, as in the ROS messages.
Nothing here needs the native library or numpy.
"""
from __future__ import annotations

import math
from array import array
from collections import Counter
from dataclasses import dataclass, field
from typing import Dict, List, NamedTuple, Optional, Tuple

Vector3 = Tuple[float, float, float]
Quaternion = Tuple[float, float, float, float]  # x, y, z, w
Covariance = Tuple[float, ...]  # 9 values, row-major 3x3

# OccupancyGrid cell values (nav_msgs): -1 unknown, 0 free, 1..100 occupied
# probability. A cell counts as occupied from this value up, as in the
# project's grid viewer; 1..OCCUPIED_THRESHOLD-1 is "possibly occupied".
# The values are those of services/common/grid/cell_values.h
# (kOccupancyShownOccupiedMin); tests/test_messages.py checks they agree.
UNKNOWN = -1
FREE = 0
OCCUPIED_THRESHOLD = 50

# diagnostic_msgs/DiagnosticStatus levels.
OK, WARN, ERROR, STALE = 0, 1, 2, 3
LEVEL_NAMES = {OK: "OK", WARN: "WARN", ERROR: "ERROR", STALE: "STALE"}


@dataclass(frozen=True)
class Time:
    """builtin_interfaces/Time."""

    sec: int = 0
    nanosec: int = 0

    def to_sec(self) -> float:
        return self.sec + self.nanosec * 1e-9

    def __str__(self) -> str:
        return "%d.%09d" % (self.sec, self.nanosec)


@dataclass(frozen=True)
class Header:
    """std_msgs/Header."""

    stamp: Time = Time()
    frame_id: str = ""


@dataclass(frozen=True)
class Pose:
    """geometry_msgs/Pose: position [m] and orientation (x, y, z, w)."""

    position: Vector3 = (0.0, 0.0, 0.0)
    orientation: Quaternion = (0.0, 0.0, 0.0, 1.0)


class GridCounts(NamedTuple):
    occupied: int  # value >= OCCUPIED_THRESHOLD
    possible: int  # 1 .. OCCUPIED_THRESHOLD - 1
    free: int  # 0
    unknown: int  # negative (-1)


@dataclass
class OccupancyGrid:
    """nav_msgs/OccupancyGrid. 'data' holds the cells as signed bytes,
    row-major starting at the origin cell: index = row * width + column,
    the column along the origin's x axis, the row along its y axis."""

    header: Header
    map_load_time: Time
    resolution: float  # [m/cell]
    width: int  # [cells]
    height: int  # [cells]
    origin: Pose  # corner of cell (0, 0) in header.frame_id
    data: array = field(default_factory=lambda: array("b"))

    def counts(self, threshold: int = OCCUPIED_THRESHOLD) -> GridCounts:
        """Cells by class: occupied (>= threshold), possible, free, unknown."""
        seen = Counter(self.data.tobytes())  # byte value -> cells
        histogram = [seen.get(value, 0) for value in range(256)]
        unknown = sum(histogram[128:])  # bytes 128..255 are the negative values
        free = histogram[0]
        occupied = sum(histogram[threshold:128]) if threshold < 128 else 0
        possible = sum(histogram[1:min(threshold, 128)])
        return GridCounts(occupied, possible, free, unknown)

    def is_consistent(self) -> bool:
        """True when data holds exactly width * height cells (Nav2's rule)."""
        return len(self.data) == self.width * self.height

    def cell(self, row: int, column: int) -> int:
        """Value of cell (row, column); IndexError outside the grid."""
        if not (0 <= row < self.height and 0 <= column < self.width):
            raise IndexError("cell (%d, %d) outside a %dx%d grid"
                             % (row, column, self.width, self.height))
        return self.data[row * self.width + column]

    def cell_index(self, x: float, y: float) -> Optional[Tuple[int, int]]:
        """(row, column) of the cell holding point (x, y) of header.frame_id
        [m], or None outside the grid. The origin's yaw is applied."""
        ox, oy = self.origin.position[0], self.origin.position[1]
        qx, qy, qz, qw = self.origin.orientation
        yaw = math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
        dx, dy = x - ox, y - oy
        c, s = math.cos(yaw), math.sin(yaw)
        local_x, local_y = c * dx + s * dy, -s * dx + c * dy
        column = math.floor(local_x / self.resolution)
        row = math.floor(local_y / self.resolution)
        if 0 <= row < self.height and 0 <= column < self.width:
            return row, column
        return None

    def value_at(self, x: float, y: float) -> Optional[int]:
        """Value of the cell holding point (x, y) [m], or None outside."""
        index = self.cell_index(x, y)
        return None if index is None else self.cell(*index)

    def to_numpy(self):
        """The cells as a (height, width) numpy int8 array (a copy). Needs
        numpy, which this package never requires otherwise."""
        try:
            import numpy
        except ImportError as e:
            raise ImportError("OccupancyGrid.to_numpy() needs numpy, which is not "
                              "installed; grid.data is an array('b') of the cells") from e
        if not self.is_consistent():
            raise ValueError("grid data holds %d cells, not width*height = %d*%d"
                             % (len(self.data), self.width, self.height))
        return numpy.frombuffer(self.data.tobytes(), dtype=numpy.int8).reshape(
            self.height, self.width).copy()


@dataclass(frozen=True)
class Obstacle:
    """xhmap_msgs/Obstacle: one tracked obstacle in base_link (REP-103:
    x forward, y left, z up)."""

    id: int
    position: Vector3  # [m]
    position_covariance: Covariance  # [m^2]
    velocity: Vector3  # [m/s]
    velocity_covariance: Covariance  # [m^2/s^2]
    size: Vector3  # [m] extent along x, y, z
    detection_count: int
    age: float  # [s] since the first detection


@dataclass
class ObstacleArray:
    """xhmap_msgs/ObstacleArray: the confirmed tracks of one frame."""

    header: Header
    obstacles: List[Obstacle] = field(default_factory=list)


@dataclass(frozen=True)
class KeyValue:
    key: str
    value: str


@dataclass
class DiagnosticStatus:
    """diagnostic_msgs/DiagnosticStatus."""

    level: int
    name: str
    message: str
    hardware_id: str
    values: List[KeyValue] = field(default_factory=list)

    @property
    def level_name(self) -> str:
        return LEVEL_NAMES.get(self.level, str(self.level))

    def as_dict(self) -> Dict[str, str]:
        """The values by key (the last one wins if a key repeats)."""
        return {kv.key: kv.value for kv in self.values}


@dataclass
class DiagnosticArray:
    """diagnostic_msgs/DiagnosticArray."""

    header: Header
    status: List[DiagnosticStatus] = field(default_factory=list)


@dataclass(frozen=True)
class Imu:
    """sensor_msgs/Imu. A covariance whose first element is -1 means the
    quantity is not measured."""

    header: Header
    orientation: Quaternion
    orientation_covariance: Covariance
    angular_velocity: Vector3  # [rad/s]
    angular_velocity_covariance: Covariance
    linear_acceleration: Vector3  # [m/s^2]
    linear_acceleration_covariance: Covariance

    def roll_pitch(self) -> Tuple[float, float]:
        """Roll and pitch [rad] of the orientation (Z-Y-X decomposition; the
        quaternion is normalised first). ValueError if it cannot be."""
        x, y, z, w = self.orientation
        norm = math.sqrt(x * x + y * y + z * z + w * w)
        if not math.isfinite(norm) or norm < 1e-6:
            raise ValueError("orientation %r is not a rotation" % (self.orientation,))
        x, y, z, w = x / norm, y / norm, z / norm, w / norm
        roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
        pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
        return roll, pitch
