"""The output of xhmap_service_probe (tests/services/service_probe.cpp),
parsed into records. One line per record:

  READY probe
  GRID n=K stamp=SEC.NANOSEC occupied=A/B free=C/D size=WxH outside=E
  TRACKS n=K ID:X:Y ...
  DIAG name=NAME level=L tilt=T bad=N rate=R | KEY=VALUE ...
  CELLS stamp=SEC.NANOSEC resolution=R unknown=U free=F occupied=O  (--cells)
  DISPARITY stamp=SEC.NANOSEC bytes=B size=WxH f=F t=T            (--disparity)

(in a DIAG line the probe writes the values' spaces, and the tilt's, as
'_'). Lines that start with another word are not the probe's records (DDS
log output, error messages) and give None; a line that starts with one of
these words but does not have its form raises ProbeFormatError.
"""
import math
import re
from dataclasses import dataclass, field


class ProbeFormatError(ValueError):
    """A probe line that does not have the form of its record."""


@dataclass(frozen=True)
class Ready:
    what: str


@dataclass(frozen=True)
class Grid:
    """One grid, checked by the probe against the discs and points it was given."""

    n: int
    stamp_s: float
    occupied: int  # discs holding an occupied cell (>= 50)
    occupied_expected: int
    free: int  # points on a free cell (0)
    free_expected: int
    width: int  # [cells]
    height: int  # [cells]
    outside: int  # occupied cells farther than the margin from every disc

    @property
    def good(self):
        """Every disc occupied and every point free."""
        return self.occupied == self.occupied_expected and self.free == self.free_expected


@dataclass(frozen=True)
class Tracks:
    n: int
    positions: dict = field(default_factory=dict)  # track id -> (x, y) in base_link [m]


@dataclass(frozen=True)
class Cells:
    """The cell counts of the grid the GRID line before it described."""

    stamp: str  # SEC.NANOSEC as printed, exact
    resolution: float  # [m]
    unknown: int
    free: int
    occupied: int


@dataclass(frozen=True)
class Disparity:
    """One disparity frame the probe took."""

    stamp: str  # SEC.NANOSEC as printed, exact
    size_bytes: int  # serialized
    width: int
    height: int
    focal_px: float
    baseline_m: float


@dataclass(frozen=True)
class Diag:
    """One DiagnosticStatus; 'values' holds all its key/value pairs."""

    name: str
    level: int
    tilt: str
    bad: str
    rate: str
    values: dict = field(default_factory=dict)

    def number(self, key):
        """Value 'key' as a float; nan when it is missing or not a number."""
        try:
            return float(self.values.get(key, "nan"))
        except ValueError:
            return math.nan

    @property
    def bad_count(self):
        """The bad_samples value as an integer, None when it is not one."""
        return int(self.bad) if self.bad.isdigit() else None


_FORMS = {
    "READY": re.compile(r"READY (\S+)"),
    "GRID": re.compile(r"GRID n=(\d+) stamp=(-?\d+\.\d{9}) occupied=(\d+)/(\d+) free=(\d+)/(\d+) "
                       r"size=(\d+)x(\d+) outside=(\d+)"),
    "TRACKS": re.compile(r"TRACKS n=(\d+)((?: \d+:[^\s:]+:[^\s:]+)*)"),
    "DIAG": re.compile(r"DIAG name=(\S+) level=(-?\d+) tilt=(\S*) bad=(.*?) rate=(.*?) \|(.*)"),
    "CELLS": re.compile(r"CELLS stamp=(-?\d+\.\d{9}) resolution=(\S+) unknown=(\d+) free=(\d+) "
                        r"occupied=(\d+)"),
    "DISPARITY": re.compile(r"DISPARITY stamp=(-?\d+\.\d{9}) bytes=(\d+) size=(\d+)x(\d+) "
                            r"f=(\S+) t=(\S+)"),
}
_EXPECTED = {
    "READY": "READY WHAT",
    "GRID": "GRID n=K stamp=SEC.NANOSEC occupied=A/B free=C/D size=WxH outside=E",
    "TRACKS": "TRACKS n=K ID:X:Y ...",
    "DIAG": "DIAG name=NAME level=L tilt=T bad=N rate=R |[ KEY=VALUE]...",
    "CELLS": "CELLS stamp=SEC.NANOSEC resolution=R unknown=U free=F occupied=O",
    "DISPARITY": "DISPARITY stamp=SEC.NANOSEC bytes=B size=WxH f=F t=T",
}
_DIAG_VALUE = re.compile(r" ([\w.]+)=(\S*)")


def _malformed(line, word, why=""):
    return ProbeFormatError("not a probe %s line%s: %r (expected %r)"
                            % (word, why and " (%s)" % why, line, _EXPECTED[word]))


def parse_line(line):
    """The record of one probe output line, or None for a line that is not one."""
    line = line.rstrip("\n")
    word = line.split(" ", 1)[0]
    form = _FORMS.get(word)
    if form is None:
        return None
    m = form.fullmatch(line)
    if m is None:
        raise _malformed(line, word)
    if word == "READY":
        return Ready(m.group(1))
    if word == "GRID":
        g = [int(v) for i, v in enumerate(m.groups()) if i != 1]
        return Grid(g[0], float(m.group(2)), *g[1:])
    if word == "TRACKS":
        positions = {}
        for item in m.group(2).split():
            track_id, x, y = item.split(":")
            try:
                positions[int(track_id)] = (float(x), float(y))
            except ValueError:
                raise _malformed(line, word, "track %r" % item) from None
        return Tracks(int(m.group(1)), positions)
    try:
        if word == "CELLS":
            return Cells(m.group(1), float(m.group(2)), *(int(v) for v in m.groups()[2:]))
        if word == "DISPARITY":
            return Disparity(m.group(1), int(m.group(2)), int(m.group(3)), int(m.group(4)),
                             float(m.group(5)), float(m.group(6)))
    except ValueError:
        raise _malformed(line, word, "not a number") from None
    return Diag(m.group(1), int(m.group(2)), m.group(3), m.group(4), m.group(5),
                dict(_DIAG_VALUE.findall(m.group(6))))


def records(lines, kind=None):
    """The records of 'lines', only those of class 'kind' if given."""
    out = (parse_line(line) for line in lines)
    return [r for r in out if r is not None and (kind is None or isinstance(r, kind))]


def grids(lines):
    return records(lines, Grid)


def tracks(lines):
    return records(lines, Tracks)


def diags(lines, name=None):
    """The DIAG records of 'lines', of status 'name' only if given."""
    return [d for d in records(lines, Diag) if name is None or d.name == name]


def expectation_args(discs, points):
    """The probe's options for discs that must hold an occupied cell
    ((x, y, radius) [m]) and points that must be free ((x, y) [m])."""
    args = []
    for x, y, r in discs:
        args += ["--occupied", "%g,%g,%g" % (x, y, r)]
    for x, y in points:
        args += ["--free", "%g,%g" % (x, y)]
    return args
