"""SIGKILL of the tilt service mid-run, and its restart (tilt_kill,
tilt_kill_rolled)."""
import math
import signal
import time

from xhmap_testing import probe, scene

from service_run import (LEASE_DURATION_S, LIVE_TILT, STALE_TILT, check_flow_past_lease,
                         check_grids_flow, last_matching, median)

# Tilt the shipped floor calibration (config/floor_calibration.yaml) was
# made at [deg]: what the obstacle service runs on when the tilt is stale.
CALIBRATED_ROLL_DEG = 0.0
CALIBRATED_PITCH_DEG = math.degrees(0.1)


def check_applied_tilt(run, line, roll_deg, pitch_deg, tolerance_deg, what):
    """The tilt the obstacle service's DIAG 'line' says it applied, and the
    roll compensation that gave (roll minus the calibrated roll) before the
    floor's residual roll was added."""
    diag = probe.parse_line(line) if line else None
    keys = ("roll_deg", "pitch_deg", "roll_compensation_deg", "roll_residual_deg")
    got = [diag.number(k) if diag else math.nan for k in keys]
    # roll_compensation_deg is 0 when the rotation moves no pixel (then
    # nothing of the residual was applied either).
    got = got[:2] + [got[2] - got[3] if got[2] != 0.0 else 0.0]
    want = [roll_deg, pitch_deg, roll_deg - CALIBRATED_ROLL_DEG]
    run.check(all(abs(g - w) <= tolerance_deg for g, w in zip(got, want)),
              "%s: roll %.3f, pitch %.3f, roll compensation %.3f deg (expected %.3f, %.3f, %.3f)"
              % tuple([what] + got + want))


def outside_median(lines):
    """Median count of occupied cells outside the obstacles over the grids of 'lines'."""
    return median([g.outside for g in probe.grids(lines)])


def scenario_tilt_kill(run, rolled):
    """SIGKILL the tilt service mid-run and restart it. Level camera: the
    grids stay right on the calibrated tilt. Camera rolled 4 degrees: the
    IMU's roll stops with the tilt and the floor's roll keeps the rolled
    floor off the grid until it resumes. Past the killed participant's lease grids and
    diagnostics keep flowing; only the killed process's shared-memory files
    may remain, and they are removed."""
    tilt_config = "tilt_rolled.yaml" if rolled else "tilt.yaml"
    tilt = run.start("tilt", tilt_config)
    run.start("obstacles")
    run.start("camera", "camera_rolled.yaml" if rolled else "camera.yaml")
    watch = run.probe(LEASE_DURATION_S + 60)
    expected_deg = scene.ROLLED_SCENE_ROLL_DEG if rolled else 0.0

    # Live tilt.
    run.check(run.wait_for(watch, LIVE_TILT, 30) is not None, "diagnostics report live tilt")
    run.check(run.wait_good_grids(watch, 5, 30), "with live tilt 5 grids in a row mark the "
              "obstacles and the floor")
    mark = watch.line_count()
    time.sleep(3)
    check_applied_tilt(run, last_matching(watch.lines(mark), LIVE_TILT), expected_deg,
                       scene.TILT_PITCH_DEG, 0.3, "it applies the measured tilt")
    live_outside = outside_median(watch.lines(mark))

    # SIGKILL: no chance to leave the domain or release shared memory. Its
    # files are those it has open or mapped, and the semaphores of its ports.
    run.note_killed(tilt)
    tilt.stop(signal.SIGKILL)
    killed_at = time.monotonic()
    run.check(tilt.returncode == -signal.SIGKILL,
              "the tilt service is SIGKILLed (status %s)" % tilt.returncode)
    mark = watch.line_count()
    run.check(run.wait_for(watch, STALE_TILT, 6, mark) is not None,
              "after the kill diagnostics warn of stale tilt")
    mark_stale = watch.line_count()
    check_applied_tilt(run, last_matching(watch.lines(mark), STALE_TILT), CALIBRATED_ROLL_DEG,
                       CALIBRATED_PITCH_DEG, 1e-3, "it applies the calibrated tilt")
    if rolled:
        time.sleep(6)
        check_grids_flow(run, probe.grids(watch.lines(mark_stale)), 6,
                         "the obstacle service keeps publishing")
        # Without the IMU the floor still measures the roll (floor_roll in
        # config/pipeline.yaml): compensated from the floor alone, the rolled
        # floor does not show as obstacles.
        line = last_matching(watch.lines(mark_stale), STALE_TILT)
        diag = probe.parse_line(line) if line else None
        floor_deg = diag.number("roll_compensation_deg") if diag else math.nan
        source = diag.values.get("roll_source") if diag else None
        run.check(abs(floor_deg - expected_deg) <= 0.3 and source == "floor",
                  "the floor gives the roll: %.3f deg compensated (expected %.3f), source %s"
                  % (floor_deg, expected_deg, source))
        stale_outside = outside_median(watch.lines(mark_stale))
        run.check(stale_outside <= live_outside + 10,
                  "so the rolled floor shows no obstacles: median %s cells outside the "
                  "obstacles against %s with live tilt" % (stale_outside, live_outside))
    else:
        run.check(run.wait_good_grids(watch, 5, 20, mark_stale),
                  "grids go on without tilt and still mark the obstacles and the floor")
        time.sleep(3)
        check_grids_flow(run, probe.grids(watch.lines(mark_stale)), 3,
                         "the obstacle service keeps publishing")

    # Restart while the killed participant is still within its lease.
    run.start("tilt", tilt_config)
    mark = watch.line_count()
    run.check(run.wait_for(watch, LIVE_TILT, 10, mark) is not None,
              "after restarting the tilt service diagnostics report live tilt again")
    run.check(run.wait_good_grids(watch, 5, 20, mark),
              "5 grids in a row mark the obstacles and the floor again")
    mark = watch.line_count()
    time.sleep(3)
    check_applied_tilt(run, last_matching(watch.lines(mark), LIVE_TILT), expected_deg,
                       scene.TILT_PITCH_DEG, 0.3, "compensation resumes with the measured tilt")
    if rolled:
        outside = outside_median(watch.lines(mark))
        run.check(outside <= live_outside + 10, "and the false floor obstacles are gone: median "
                  "%s cells outside the obstacles (%s before the kill)" % (outside, live_outside))

    # The killed participant's lease runs out: its peers drop it. Every
    # reader must keep receiving (a probe once went silent after a kill).
    tail = check_flow_past_lease(run, watch, killed_at,
                                 "after the killed participant's lease, grids")
    run.check(last_matching(tail, LIVE_TILT) is not None and last_matching(tail, STALE_TILT)
              is None, "the tilt stays live")
