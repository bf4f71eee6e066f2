"""ctypes binding of libxhmap_listener.so (clients/python/native/xhmap_listener.h).

The structs below mirror the header; load_library() checks their sizes
against the library's own before anything is called, so a library built from
another version of the header is refused instead of misread.
"""
from __future__ import annotations

import ctypes
import os
import threading
from array import array
from ctypes import (POINTER, Structure, c_char, c_char_p, c_double, c_float, c_int32, c_int8,
                    c_size_t, c_uint32, c_uint64, c_uint8, c_void_p)
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from .messages import (DiagnosticArray, DiagnosticStatus, Header, Imu, KeyValue, Obstacle,
                       ObstacleArray, OccupancyGrid, Pose, Time)

ENV_LIBRARY = "XHMAP_LISTENER_LIB"
LIBRARY_FILE = "libxhmap_listener.so"
API_VERSION = 2

# Listener kinds and take results (xhmap_listener.h).
GRID, TRACKS, DIAGNOSTICS, IMU = 0, 1, 2, 3
OK, TIMEOUT, WRONG_KIND, INVALID_ARGUMENT, ERROR = 0, 1, 2, 3, 4
RESULT_NAMES = {OK: "OK", TIMEOUT: "TIMEOUT", WRONG_KIND: "WRONG_KIND",
                INVALID_ARGUMENT: "INVALID_ARGUMENT", ERROR: "ERROR"}


class ListenerError(RuntimeError):
    """A listener could not be created or used."""


class LibraryError(ListenerError):
    """libxhmap_listener.so cannot be found, loaded or trusted."""


class LibraryNotFoundError(LibraryError):
    """No libxhmap_listener.so where XHMAP_LISTENER_LIB or the search says."""


class CTime(Structure):
    _fields_ = [("sec", c_int32), ("nanosec", c_uint32)]


class CHeader(Structure):
    _fields_ = [("stamp", CTime), ("frame_id", c_char_p)]


class CGrid(Structure):
    _fields_ = [
        ("header", CHeader),
        ("map_load_time", CTime),
        ("resolution_m", c_float),
        ("width", c_uint32),
        ("height", c_uint32),
        ("origin_position_m", c_double * 3),
        ("origin_orientation", c_double * 4),
        ("data", POINTER(c_int8)),
        ("data_size", c_uint32),
    ]


class CObstacle(Structure):
    _fields_ = [
        ("id", c_uint32),
        ("detection_count", c_uint32),
        ("position_m", c_double * 3),
        ("position_covariance", c_double * 9),
        ("velocity_mps", c_double * 3),
        ("velocity_covariance", c_double * 9),
        ("size_m", c_double * 3),
        ("age_s", c_double),
    ]


class CTracks(Structure):
    _fields_ = [("header", CHeader), ("obstacles", POINTER(CObstacle)),
                ("obstacle_count", c_uint32)]


class CKeyValue(Structure):
    _fields_ = [("key", c_char_p), ("value", c_char_p)]


class CDiagnosticStatus(Structure):
    _fields_ = [
        ("level", c_uint8),
        ("name", c_char_p),
        ("message", c_char_p),
        ("hardware_id", c_char_p),
        ("values", POINTER(CKeyValue)),
        ("value_count", c_uint32),
    ]


class CDiagnostics(Structure):
    _fields_ = [("header", CHeader), ("status", POINTER(CDiagnosticStatus)),
                ("status_count", c_uint32)]


class CImu(Structure):
    _fields_ = [
        ("header", CHeader),
        ("orientation", c_double * 4),
        ("orientation_covariance", c_double * 9),
        ("angular_velocity_radps", c_double * 3),
        ("angular_velocity_covariance", c_double * 9),
        ("linear_acceleration_mps2", c_double * 3),
        ("linear_acceleration_covariance", c_double * 9),
    ]


# Names xhmap_listener_struct_size() knows, with the ctypes mirror of each.
STRUCTS = {
    "time": CTime,
    "header": CHeader,
    "grid": CGrid,
    "obstacle": CObstacle,
    "tracks": CTracks,
    "key_value": CKeyValue,
    "diagnostic_status": CDiagnosticStatus,
    "diagnostics": CDiagnostics,
    "imu": CImu,
}

# Per kind: the take function and the struct it returns.
TAKE = {
    GRID: ("xhmap_listener_take_grid", CGrid),
    TRACKS: ("xhmap_listener_take_tracks", CTracks),
    DIAGNOSTICS: ("xhmap_listener_take_diagnostics", CDiagnostics),
    IMU: ("xhmap_listener_take_imu", CImu),
}


def library_candidates() -> List[Path]:
    """Where the library is looked for when XHMAP_LISTENER_LIB is unset: in
    the package folder (an install puts it there) and beside it (the build
    tree: BUILD/clients/python/{libxhmap_listener.so,xhmap_listener/})."""
    here = Path(__file__).resolve().parent
    return [here / LIBRARY_FILE, here.parent / LIBRARY_FILE]


def find_library() -> Path:
    """The library path; LibraryNotFoundError says what was tried."""
    explicit = os.environ.get(ENV_LIBRARY)
    if explicit:
        path = Path(explicit)
        if not path.is_file():
            raise LibraryNotFoundError(
                "%s=%s: no such file. Point %s at %s (built by the CMake target "
                "xhmap_listener in clients/python), or unset it to search %s"
                % (ENV_LIBRARY, explicit, ENV_LIBRARY, LIBRARY_FILE,
                   ", ".join(str(c.parent) for c in library_candidates())))
        return path
    for candidate in library_candidates():
        if candidate.is_file():
            return candidate
    raise LibraryNotFoundError(
        "%s not found (looked for %s). Build the CMake target xhmap_listener and import the "
        "package from BUILD/clients/python, or set %s to the library's path"
        % (LIBRARY_FILE, " and ".join(str(c) for c in library_candidates()), ENV_LIBRARY))


class Native:
    """The loaded library with its functions declared."""

    def __init__(self, path: Path):
        self.path = path
        try:
            lib = ctypes.CDLL(str(path))
        except OSError as e:
            raise LibraryError("cannot load %s: %s" % (path, e)) from e
        try:
            lib.xhmap_listener_api_version.restype = c_int32
            lib.xhmap_listener_api_version.argtypes = []
            lib.xhmap_listener_struct_size.restype = c_size_t
            lib.xhmap_listener_struct_size.argtypes = [c_char_p]
        except AttributeError as e:
            raise LibraryError("%s is not libxhmap_listener: %s" % (path, e)) from e
        version = lib.xhmap_listener_api_version()
        if version != API_VERSION:
            raise LibraryError("%s has API version %d; this package needs %d"
                               % (path, version, API_VERSION))
        for name, struct in STRUCTS.items():
            size = lib.xhmap_listener_struct_size(name.encode())
            if size != ctypes.sizeof(struct):
                raise LibraryError("%s: struct %s is %d bytes in the library and %d here"
                                   % (path, name, size, ctypes.sizeof(struct)))
        lib.xhmap_listener_create_limited.restype = c_void_p
        lib.xhmap_listener_create_limited.argtypes = [c_int32, c_int32, c_char_p, c_char_p,
                                                      c_char_p, c_uint32, POINTER(c_char),
                                                      c_size_t]
        lib.xhmap_listener_dropped.restype = c_int32
        lib.xhmap_listener_dropped.argtypes = [c_void_p, POINTER(c_uint64), POINTER(c_uint64)]
        lib.xhmap_listener_destroy.restype = None
        lib.xhmap_listener_destroy.argtypes = [c_void_p]
        lib.xhmap_listener_topic_name.restype = c_char_p
        lib.xhmap_listener_topic_name.argtypes = [c_void_p]
        lib.xhmap_listener_matched_writers.restype = c_int32
        lib.xhmap_listener_matched_writers.argtypes = [c_void_p]
        for function, struct in TAKE.values():
            f = getattr(lib, function)
            f.restype = c_int32
            f.argtypes = [c_void_p, c_int32, POINTER(POINTER(struct))]
        self.lib = lib

    def create(self, kind: int, domain_id: int, ros_namespace: str, transport: str,
               profiles_file: str, max_sample_bytes: int = 0) -> int:
        error = ctypes.create_string_buffer(1024)
        handle = self.lib.xhmap_listener_create_limited(kind, domain_id, ros_namespace.encode(),
                                                        transport.encode(), profiles_file.encode(),
                                                        max_sample_bytes, error, len(error))
        if not handle:
            raise ListenerError(error.value.decode("utf-8", "replace"))
        return handle

    def destroy(self, handle: int) -> None:
        self.lib.xhmap_listener_destroy(handle)

    def topic_name(self, handle: int) -> str:
        return _text(self.lib.xhmap_listener_topic_name(handle))

    def matched_writers(self, handle: int) -> int:
        return self.lib.xhmap_listener_matched_writers(handle)

    def dropped(self, handle: int) -> Tuple[int, int]:
        malformed, oversized = c_uint64(0), c_uint64(0)
        self.lib.xhmap_listener_dropped(handle, ctypes.byref(malformed), ctypes.byref(oversized))
        return malformed.value, oversized.value

    def take(self, kind: int, handle: int, timeout_ms: int):
        """The next message as a Python object, or None on timeout."""
        function, struct = TAKE[kind]
        sample = POINTER(struct)()
        result = getattr(self.lib, function)(handle, timeout_ms, ctypes.byref(sample))
        if result == TIMEOUT:
            return None
        if result != OK:
            raise ListenerError("%s returned %s" % (function, RESULT_NAMES.get(result, result)))
        return CONVERT[kind](sample.contents)


_lock = threading.Lock()
_loaded: Dict[Path, Native] = {}


def load_library(path: Optional[os.PathLike] = None) -> Native:
    """The library at 'path', else find_library()'s; loaded once per path."""
    resolved = Path(path) if path is not None else find_library()
    if path is not None and not resolved.is_file():
        raise LibraryNotFoundError("%s: no such file" % resolved)
    resolved = resolved.resolve()
    with _lock:
        if resolved not in _loaded:
            _loaded[resolved] = Native(resolved)
        return _loaded[resolved]


def _text(raw: Optional[bytes]) -> str:
    return raw.decode("utf-8", "replace") if raw else ""


def _time(t: CTime) -> Time:
    return Time(t.sec, t.nanosec)


def _header(h: CHeader) -> Header:
    return Header(_time(h.stamp), _text(h.frame_id))


def grid_from_c(g: CGrid) -> OccupancyGrid:
    data = array("b")
    if g.data_size:
        data.frombytes(ctypes.string_at(g.data, g.data_size))
    return OccupancyGrid(
        header=_header(g.header),
        map_load_time=_time(g.map_load_time),
        resolution=g.resolution_m,
        width=g.width,
        height=g.height,
        origin=Pose(tuple(g.origin_position_m), tuple(g.origin_orientation)),
        data=data)


def tracks_from_c(t: CTracks) -> ObstacleArray:
    obstacles = []
    for i in range(t.obstacle_count):
        o = t.obstacles[i]
        obstacles.append(Obstacle(
            id=o.id,
            position=tuple(o.position_m),
            position_covariance=tuple(o.position_covariance),
            velocity=tuple(o.velocity_mps),
            velocity_covariance=tuple(o.velocity_covariance),
            size=tuple(o.size_m),
            detection_count=o.detection_count,
            age=o.age_s))
    return ObstacleArray(_header(t.header), obstacles)


def diagnostics_from_c(d: CDiagnostics) -> DiagnosticArray:
    status = []
    for i in range(d.status_count):
        s = d.status[i]
        values = [KeyValue(_text(s.values[j].key), _text(s.values[j].value))
                  for j in range(s.value_count)]
        status.append(DiagnosticStatus(s.level, _text(s.name), _text(s.message),
                                       _text(s.hardware_id), values))
    return DiagnosticArray(_header(d.header), status)


def imu_from_c(m: CImu) -> Imu:
    return Imu(
        header=_header(m.header),
        orientation=tuple(m.orientation),
        orientation_covariance=tuple(m.orientation_covariance),
        angular_velocity=tuple(m.angular_velocity_radps),
        angular_velocity_covariance=tuple(m.angular_velocity_covariance),
        linear_acceleration=tuple(m.linear_acceleration_mps2),
        linear_acceleration_covariance=tuple(m.linear_acceleration_covariance))


CONVERT = {GRID: grid_from_c, TRACKS: tracks_from_c, DIAGNOSTICS: diagnostics_from_c,
           IMU: imu_from_c}
