"""Listener: receives one xhmap topic through libxhmap_listener.so."""
from __future__ import annotations

import atexit
import math
import os
import threading
import time
import weakref
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator, Optional, Tuple

from . import _native
from ._native import ListenerError

PROFILES_FILE = "xhmap_profiles.xml"
MAX_DOMAIN_ID = 232


@dataclass(frozen=True)
class Topic:
    """One subscribable topic: its short name, ROS name (the DDS name is
    "rt/" + namespace + ROS name), DDS type and QoS profile."""

    short: str
    kind: int
    ros_name: str
    dds_type: str
    qos_profile: str


TOPICS = {
    "grid": Topic("grid", _native.GRID, "obstacles/grid", "nav_msgs::msg::dds_::OccupancyGrid_",
                  "map"),
    "tracks": Topic("tracks", _native.TRACKS, "obstacles/tracks",
                    "xhmap_msgs::msg::dds_::ObstacleArray_", "default"),
    "diagnostics": Topic("diagnostics", _native.DIAGNOSTICS, "diagnostics",
                         "diagnostic_msgs::msg::dds_::DiagnosticArray_", "default"),
    "imu": Topic("imu", _native.IMU, "tilt/imu", "sensor_msgs::msg::dds_::Imu_", "sensor_data"),
}


def resolve_topic(topic: str) -> Tuple[Topic, Optional[str]]:
    """The Topic and namespace that 'topic' names: a short name ("grid"), a
    ROS name ("/robot1/obstacles/grid") or a DDS name ("rt/obstacles/grid").
    The namespace is None for a short name. ValueError for anything else."""
    if topic in TOPICS:
        return TOPICS[topic], None
    name = topic.strip("/")
    if name.startswith("rt/"):
        name = name[3:]
    for t in TOPICS.values():
        if name == t.ros_name:
            return t, ""
        if name.endswith("/" + t.ros_name):
            return t, name[:-len(t.ros_name) - 1]
    raise ValueError("unknown topic %r: expected one of %s, or a topic name such as "
                     "rt/obstacles/grid or /obstacles/grid"
                     % (topic, ", ".join(sorted(TOPICS))))


def default_profiles_file() -> str:
    """The XML profiles file to load when none is given: "" when
    FASTRTPS_DEFAULT_PROFILES_FILE is set (Fast DDS loads that one itself),
    else the copy beside the package (build tree, install) or the source
    tree's qos_profiles/xhmap_profiles.xml, else ""."""
    if os.environ.get("FASTRTPS_DEFAULT_PROFILES_FILE"):
        return ""
    here = Path(__file__).resolve().parent
    candidates = [here / PROFILES_FILE]
    if len(here.parents) > 2:
        candidates.append(here.parents[2] / "qos_profiles" / PROFILES_FILE)
    for candidate in candidates:
        if candidate.is_file():
            return str(candidate)
    return ""


_open_listeners: "weakref.WeakSet[Listener]" = weakref.WeakSet()


@atexit.register
def _close_all() -> None:
    # Deletes the DDS entities before the interpreter exits, so peers see
    # this participant leave and no shared-memory segments are left behind.
    for listener in list(_open_listeners):
        listener.close()


class Listener:
    """Subscribes to one xhmap topic.

        with Listener("grid") as grids:
            grid = grids.take(timeout_s=5.0)   # OccupancyGrid or None

    topic        "grid", "tracks", "diagnostics", "imu", or a topic name
                 ("rt/robot1/obstacles/grid")
    domain_id    0..232; None reads ROS_DOMAIN_ID (0 when unset)
    namespace    ROS namespace inserted after "rt/" (default none)
    transport    participant profile of the XML file: "default" (default),
                 "localhost", "udp", "discovery_client";
                 ROS_LOCALHOST_ONLY=1 and ROS_AUTOMATIC_DISCOVERY_RANGE
                 other than SUBNET replace it, ROS_STATIC_PEERS adds to it
    profiles_file  Fast DDS XML profiles; default: default_profiles_file()
    library      path of libxhmap_listener.so; default: XHMAP_LISTENER_LIB,
                 else beside the package

    Thread-safe: take() may be called from several threads, and close()
    from any thread waits for a take in progress to finish its current
    slice (at most 0.2 s).
    """

    # The longest single wait in the library [s]: keeps Ctrl-C and close()
    # responsive while take() waits without limit.
    WAIT_SLICE_S = 0.2

    def __init__(self, topic: str, domain_id: Optional[int] = None, *,
                 namespace: Optional[str] = None, transport: Optional[str] = None,
                 profiles_file: Optional[str] = None, library: Optional[os.PathLike] = None,
                 max_sample_bytes: int = 0):
        self._handle = None
        self.topic, topic_namespace = resolve_topic(topic)
        if namespace is not None and topic_namespace is not None and \
                namespace.strip("/") != topic_namespace:
            raise ValueError("topic %r is in namespace %r, not %r"
                             % (topic, topic_namespace, namespace))
        ros_namespace = namespace if namespace is not None else (topic_namespace or "")
        if domain_id is None:
            domain = -1
        elif isinstance(domain_id, int) and 0 <= domain_id <= MAX_DOMAIN_ID:
            domain = domain_id
        else:
            raise ValueError("domain_id %r: expected an integer in [0, %d] or None for "
                             "ROS_DOMAIN_ID" % (domain_id, MAX_DOMAIN_ID))
        if profiles_file is None:
            profiles_file = default_profiles_file()
        self._lock = threading.Lock()
        self._native = _native.load_library(library)
        if not isinstance(max_sample_bytes, int) or not 0 <= max_sample_bytes < 2 ** 32:
            raise ValueError("max_sample_bytes %r: expected an integer in [0, 2**32), 0 for the "
                             "topic's default" % (max_sample_bytes,))
        self._handle = self._native.create(self.topic.kind, domain, ros_namespace,
                                           transport or "", str(profiles_file), max_sample_bytes)
        self.topic_name = self._native.topic_name(self._handle)
        _open_listeners.add(self)

    @property
    def closed(self) -> bool:
        return self._handle is None

    @property
    def matched_writers(self) -> int:
        """Publishers currently matched on the topic."""
        with self._lock:
            self._check_open()
            return self._native.matched_writers(self._handle)

    def dropped(self) -> Tuple[int, int]:
        """Samples dropped so far: (malformed, oversized). Bytes that are not a
        valid sample, and samples above max_sample_bytes, never reach take()."""
        with self._lock:
            self._check_open()
            return self._native.dropped(self._handle)

    def take(self, timeout_s: Optional[float] = None):
        """The next message (oldest first), or None if none arrives within
        timeout_s seconds. None waits without limit; 0 only polls."""
        if timeout_s is not None and not (timeout_s >= 0 and math.isfinite(timeout_s)):
            raise ValueError("timeout_s %r: expected a finite number >= 0 or None" % timeout_s)
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while True:
            wait_s = self.WAIT_SLICE_S
            if deadline is not None:
                wait_s = min(wait_s, max(0.0, deadline - time.monotonic()))
            with self._lock:
                self._check_open()
                message = self._native.take(self.topic.kind, self._handle,
                                            int(math.ceil(wait_s * 1000)))
            if message is not None:
                return message
            if deadline is not None and time.monotonic() >= deadline:
                return None

    def messages(self, count: Optional[int] = None,
                 timeout_s: Optional[float] = None) -> Iterator:
        """Yields up to 'count' messages (None: no limit); stops early when
        none arrives within timeout_s of the previous one, or on close()."""
        received = 0
        while count is None or received < count:
            try:
                message = self.take(timeout_s)
            except ListenerError:
                if self.closed:
                    return
                raise
            if message is None:
                return
            received += 1
            yield message

    def __iter__(self) -> Iterator:
        """Every message as it arrives, until close()."""
        return self.messages()

    def close(self) -> None:
        """Deletes the reader; idempotent."""
        lock = getattr(self, "_lock", None)
        if lock is None or self._handle is None:
            return
        with lock:
            if self._handle is not None:
                self._native.destroy(self._handle)
                self._handle = None
        _open_listeners.discard(self)

    def _check_open(self) -> None:
        if self._handle is None:
            raise ListenerError("listener on %s is closed" % self.topic_name)

    def __enter__(self) -> "Listener":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # never raise from a finaliser
            pass

    def __repr__(self) -> str:
        state = "closed" if self._handle is None else "open"
        return "Listener(%r, %s)" % (getattr(self, "topic_name", self.topic.short), state)
