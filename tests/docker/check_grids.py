#!/usr/bin/env python3
"""Checks what xhmap_service_probe saw of the compose deployment.

  check_grids.py --probe-args   prints the probe's --occupied/--free options
  check_grids.py LOG            checks the probe's output LOG; exit 0 pass, 1 fail

The deployment runs the default scene, config/scenes/demo.yaml, where two of
the four obstacles move at 0.1 m/s from the scene's start (its clock is the
camera's frame count). The probe checks the obstacles at their starting
positions, so only grids of the first MAX_SCENE_TIME_S seconds of the scene
are judged: by then each mover has gone at most 0.4 m, less than the disc
radius, and none hides another.
"""
import re
import sys

# Footprint centres of config/scenes/demo.yaml at scene time 0 in base_link
# [m], with the radius [m] within which a cell must be occupied (>= 50).
OCCUPIED = [
    (2.2, 0.5, 0.45),    # crate, static
    (3.2, -1.5, 0.45),   # box, walks to +y at 0.1 m/s
    (4.5, -0.3, 0.4),    # bin, static
    (5.8, 2.0, 0.45),    # cylinder, approaches at 0.1 m/s
]
# Floor points in front of the obstacles that must be free (0).
FREE = [(1.8, 0.0), (3.0, -0.3), (2.6, -1.5)]
MAX_SCENE_TIME_S = 4.0
GOOD_IN_A_ROW = 5
MIN_GRIDS = 20
SERVICES = ("xhmap_camera", "xhmap_tilt", "xhmap_obstacles")

GRID = re.compile(r"^GRID n=(\d+) .*occupied=(\d+)/(\d+) free=(\d+)/(\d+) size=(\d+)x(\d+)")
DIAG = re.compile(r"^DIAG name=(\S+) level=(\d+) tilt=(\S+)")
FRAMES = re.compile(r" frames_published=(\d+)")
TARGET_RATE = re.compile(r" target_rate_hz=([\d.]+)")


def probe_args():
    args = []
    for x, y, r in OCCUPIED:
        args += ["--occupied", "%g,%g,%g" % (x, y, r)]
    for x, y in FREE:
        args += ["--free", "%g,%g" % (x, y)]
    return args


def judge(lines):
    """Returns a list of (ok, message)."""
    grids = []  # [good, scene time upper bound or None]
    pending = []  # grids not yet followed by a camera report
    diag_names = set()
    tilt_live = False
    for line in lines:
        m = GRID.match(line)
        if m:
            good = m.group(2) == m.group(3) and m.group(4) == m.group(5)
            grids.append([good, None])
            pending.append(grids[-1])
            continue
        m = DIAG.match(line)
        if not m:
            continue
        diag_names.add(m.group(1))
        if m.group(1) == "xhmap_obstacles" and m.group(3) == "live":
            tilt_live = True
        frames, rate = FRAMES.search(line), TARGET_RATE.search(line)
        if m.group(1) == "xhmap_camera" and frames and rate and float(rate.group(1)) > 0:
            # Every pending grid came from a frame published before this
            # report: the frame count bounds its scene time from above.
            upper_s = int(frames.group(1)) / float(rate.group(1))
            for g in pending:
                g[1] = upper_s
            pending = []

    results = [(len(grids) >= MIN_GRIDS, "%d grids received (at least %d)" % (len(grids), MIN_GRIDS))]
    run = best = 0
    for good, upper_s in grids:
        if upper_s is None or upper_s > MAX_SCENE_TIME_S:
            break
        run = run + 1 if good else 0
        best = max(best, run)
    early = sum(1 for _, t in grids if t is not None and t <= MAX_SCENE_TIME_S)
    results.append((best >= GOOD_IN_A_ROW,
                    "%d grids in a row of the scene's first %.0f s (%d grids) mark all %d "
                    "obstacles occupied and %d floor points free (at least %d)"
                    % (best, MAX_SCENE_TIME_S, early, len(OCCUPIED), len(FREE), GOOD_IN_A_ROW)))
    for name in SERVICES:
        results.append((name in diag_names, "diagnostics from %s" % name))
    results.append((tilt_live, "the obstacle service reports live tilt from the tilt service"))
    return results


def main():
    if sys.argv[1:] == ["--probe-args"]:
        print(" ".join(probe_args()))
        return 0
    if len(sys.argv) != 2 or sys.argv[1].startswith("-"):
        print(__doc__, file=sys.stderr)
        return 2
    with open(sys.argv[1]) as f:
        lines = [l.rstrip("\n") for l in f]
    failed = False
    for ok, message in judge(lines):
        print("%s %s" % ("PASS" if ok else "FAIL", message))
        failed = failed or not ok
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
