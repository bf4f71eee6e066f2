"""python3 -m xhmap_listener grid|tracks|diagnostics|imu [--count N] ...

Prints one line per received message. Exit status: 0 after --count
messages (or on Ctrl-C without --count), 2 bad arguments, 3 --timeout
passed without a message, 4 library or DDS error, 130 Ctrl-C before --count.
"""
from __future__ import annotations

import argparse
import math
import sys
from typing import List, Optional

from ._native import ListenerError
from .listener import MAX_DOMAIN_ID, TOPICS, Listener
from .messages import DiagnosticArray, Imu, ObstacleArray, OccupancyGrid

EXIT_OK, EXIT_USAGE, EXIT_TIMEOUT, EXIT_ERROR, EXIT_INTERRUPTED = 0, 2, 3, 4, 130


def format_grid(g: OccupancyGrid) -> str:
    c = g.counts()
    line = ("grid stamp=%s frame=%s size=%dx%d resolution=%.3f origin=(%.3f,%.3f) "
            "occupied=%d possible=%d free=%d unknown=%d"
            % (g.header.stamp, g.header.frame_id or "-", g.width, g.height, g.resolution,
               g.origin.position[0], g.origin.position[1], c.occupied, c.possible, c.free,
               c.unknown))
    if not g.is_consistent():
        line += " cells=%d(!=%dx%d)" % (len(g.data), g.width, g.height)
    return line


def format_tracks(t: ObstacleArray) -> str:
    items = ["%d:(%.3f,%.3f)" % (o.id, o.position[0], o.position[1]) for o in t.obstacles]
    return " ".join(["tracks stamp=%s frame=%s n=%d" % (t.header.stamp, t.header.frame_id or "-",
                                                          len(t.obstacles))] + items)


def format_diagnostics(d: DiagnosticArray) -> str:
    parts = []
    for s in d.status:
        values = " ".join("%s=%s" % (kv.key, kv.value.replace(" ", "_")) for kv in s.values)
        parts.append(("%s %s %r %s" % (s.name, s.level_name, s.message, values)).rstrip())
    return "diagnostics stamp=%s n=%d %s" % (d.header.stamp, len(d.status), " | ".join(parts))


def format_imu(m: Imu) -> str:
    try:
        roll, pitch = m.roll_pitch()
        angles = "roll=%.3fdeg pitch=%.3fdeg" % (math.degrees(roll), math.degrees(pitch))
    except ValueError:
        angles = "roll=? pitch=?"
    a = m.linear_acceleration
    return ("imu stamp=%s frame=%s %s accel=(%.3f,%.3f,%.3f)"
            % (m.header.stamp, m.header.frame_id or "-", angles, a[0], a[1], a[2]))


FORMATS = {"grid": format_grid, "tracks": format_tracks, "diagnostics": format_diagnostics,
           "imu": format_imu}


def _domain(text: str) -> int:
    value = int(text)
    if not 0 <= value <= MAX_DOMAIN_ID:
        raise argparse.ArgumentTypeError("%s is not in [0, %d]" % (text, MAX_DOMAIN_ID))
    return value


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError("%s is not a positive integer" % text)
    return value


def _seconds(text: str) -> float:
    value = float(text)
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError("%s is not a positive number of seconds" % text)
    return value


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python3 -m xhmap_listener",
        description="Print the xhmap topics, one line per message, without ROS.",
        epilog="Exit status: 0 done, 2 bad arguments, 3 timeout, 4 library or DDS error.")
    p.add_argument("topic", choices=sorted(TOPICS), help="what to listen to")
    p.add_argument("--count", type=_positive_int, help="stop after N messages")
    p.add_argument("--domain", type=_domain, help="DDS domain (default: ROS_DOMAIN_ID or 0)")
    p.add_argument("--namespace", help="ROS namespace of the topics (default: none)")
    p.add_argument("--timeout", type=_seconds,
                   help="give up (status 3) when no message arrives for S seconds")
    p.add_argument("--transport", help="participant profile (default: localhost)")
    p.add_argument("--profiles", help="Fast DDS XML profiles file")
    return p


def main(argv: Optional[List[str]] = None) -> int:
    args = parser().parse_args(argv)  # exits with status 2 on bad arguments
    received = 0
    try:
        with Listener(args.topic, args.domain, namespace=args.namespace,
                      transport=args.transport, profiles_file=args.profiles) as listener:
            show = FORMATS[args.topic]
            for message in listener.messages(args.count, args.timeout):
                print(show(message), flush=True)
                received += 1
    except ListenerError as e:
        print("xhmap_listener: %s" % e, file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        return EXIT_OK if args.count is None else EXIT_INTERRUPTED
    except BrokenPipeError:
        return EXIT_OK
    if args.count is not None and received < args.count:
        print("xhmap_listener: %d of %d messages on %s within %g s"
              % (received, args.count, args.topic, args.timeout), file=sys.stderr)
        return EXIT_TIMEOUT
    if args.count is None and args.timeout is not None:
        print("xhmap_listener: no message on %s for %g s" % (args.topic, args.timeout),
              file=sys.stderr)
        return EXIT_TIMEOUT
    return EXIT_OK
