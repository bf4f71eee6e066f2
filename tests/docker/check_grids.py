#!/usr/bin/env python3
"""Judges what xhmap_service_probe saw of the compose deployment.

  PYTHONPATH=tests/support check_grids.py LOG
      checks the probe's output LOG; exit 0 pass, 1 fail, 2 bad arguments

The deployment runs the default scene, config/scenes/demo.yaml, where two of
the four obstacles move at 0.1 m/s from the scene's start (its clock is the
camera's frame count). The probe checks the obstacles at their starting
positions (xhmap_testing.scene), so only grids of the first
MAX_SCENE_TIME_S seconds of the scene are judged: by then each mover has
gone at most 0.4 m, less than the disc radius, and none hides another.
"""
import sys

from xhmap_testing import probe, scene

MAX_SCENE_TIME_S = 4.0
GOOD_IN_A_ROW = 5
MIN_GRIDS = 20
SERVICES = ("xhmap_camera", "xhmap_tilt", "xhmap_obstacles")


def probe_args():
    """The probe's options for the scene's obstacles and free floor at time 0."""
    return probe.expectation_args(scene.discs(), scene.FREE_POINTS)


def judge(lines):
    """Returns a list of (ok, message)."""
    grids = []  # [good, scene time upper bound or None]
    pending = []  # grids not yet followed by a camera report
    diag_names = set()
    tilt_live = False
    for record in probe.records(lines):
        if isinstance(record, probe.Grid):
            grids.append([record.good, None])
            pending.append(grids[-1])
            continue
        if not isinstance(record, probe.Diag):
            continue
        diag_names.add(record.name)
        if record.name == "xhmap_obstacles" and record.tilt == "live":
            tilt_live = True
        frames, rate = record.values.get("frames_published"), record.number("target_rate_hz")
        if record.name == "xhmap_camera" and frames and frames.isdigit() and rate > 0:
            # Every pending grid came from a frame published before this
            # report: the frame count bounds its scene time from above.
            upper_s = int(frames) / rate
            for g in pending:
                g[1] = upper_s
            pending = []

    results = [(len(grids) >= MIN_GRIDS,
                "%d grids received (at least %d)" % (len(grids), MIN_GRIDS))]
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
                    % (best, MAX_SCENE_TIME_S, early, len(scene.OBSTACLES),
                       len(scene.FREE_POINTS), GOOD_IN_A_ROW)))
    for name in SERVICES:
        results.append((name in diag_names, "diagnostics from %s" % name))
    results.append((tilt_live, "the obstacle service reports live tilt from the tilt service"))
    return results


def report(lines):
    """Prints judge()'s results; True when all passed."""
    passed = True
    for ok, message in judge(lines):
        print("%s %s" % ("PASS" if ok else "FAIL", message), flush=True)
        passed = passed and ok
    return passed


def main():
    if len(sys.argv) != 2 or sys.argv[1].startswith("-"):
        print(__doc__, file=sys.stderr)
        return 2
    with open(sys.argv[1]) as f:
        lines = [l.rstrip("\n") for l in f]
    return 0 if report(lines) else 1


if __name__ == "__main__":
    sys.exit(main())
