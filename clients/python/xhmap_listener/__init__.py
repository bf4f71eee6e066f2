"""Receive the xhmap DDS topics from Python, without ROS.

    from xhmap_listener import Listener
    with Listener("grid", domain_id=0) as grids:
        for grid in grids.messages(count=10):
            print(grid.header.stamp, grid.width, grid.height, grid.counts())

Topics: "grid" (rt/obstacles/grid, nav_msgs/OccupancyGrid), "tracks"
(rt/obstacles/tracks, xhmap_msgs/ObstacleArray), "diagnostics"
(rt/diagnostics, diagnostic_msgs/DiagnosticArray), "imu" (rt/tilt/imu,
sensor_msgs/Imu). Messages are the dataclasses of xhmap_listener.messages.

The DDS work is done by libxhmap_listener.so (built by CMake in
clients/python), found through XHMAP_LISTENER_LIB or beside this package.
Only the standard library is needed; OccupancyGrid.to_numpy() uses numpy
when it is installed.
"""
from ._native import (ENV_LIBRARY, LibraryError, LibraryNotFoundError, ListenerError,
                      find_library, load_library)
from .listener import TOPICS, Listener, Topic, default_profiles_file, resolve_topic
from .messages import (DiagnosticArray, DiagnosticStatus, GridCounts, Header, Imu, KeyValue,
                       Obstacle, ObstacleArray, OccupancyGrid, Pose, Time)

__all__ = [
    "ENV_LIBRARY", "LibraryError", "LibraryNotFoundError", "ListenerError", "find_library",
    "load_library", "TOPICS", "Listener", "Topic", "default_profiles_file", "resolve_topic",
    "DiagnosticArray", "DiagnosticStatus", "GridCounts", "Header", "Imu", "KeyValue", "Obstacle",
    "ObstacleArray", "OccupancyGrid", "Pose", "Time",
]
