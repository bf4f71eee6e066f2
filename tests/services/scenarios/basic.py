"""The services running together: grids and tracks, a stopped and restarted
tilt service, a restarted obstacle service, a Cyclone DDS reader and
writer."""
import math
import signal
import time

from xhmap_testing import probe, scene

from service_run import LIVE_TILT, STALE_TILT, last_matching


def scenario_grid(run):
    """The grid marks each obstacle occupied and the floor free; a track
    sits at each obstacle and keeps its id."""
    for name in ("tilt", "obstacles", "camera"):
        run.start(name)
    watch = run.probe(40)
    run.check(run.wait_good_grids(watch, 5, 30),
              "5 grids in a row mark all %d obstacles occupied and %d floor points free"
              % (len(scene.OBSTACLES), len(scene.FREE_POINTS)))
    time.sleep(4)
    # The shipped floor mode is the ground profile: the demo's flat floor
    # is seen out to the XH-map's 6.5 m, with the scene's 0.15 px of
    # disparity noise measured on it.
    line = last_matching(watch.lines(), LIVE_TILT)
    diag = probe.parse_line(line) if line else None
    seen = diag.number("ground_seen_to_m") if diag else math.nan
    noise = diag.number("floor_noise_px") if diag else math.nan
    run.check(seen >= 6.0, "the ground profile sees the floor to %.2f m (>= 6)" % seen)
    run.check(0.05 <= noise <= 0.5, "floor noise %.3f px measured (0.05 .. 0.5)" % noise)
    folded = diag.number("depth_folded_pixels") if diag else math.nan
    run.check(folded >= 0, "the depth fold's pixels are reported (%s)" % folded)
    kernels = diag.values.get("xh_kernels", "") if diag else ""
    run.check(kernels in ("avx512", "avx2", "sse2", "portable"),
              "the XH stage's kernels are named (%r)" % kernels)
    history = probe.tracks(watch.lines())[-20:]
    run.check(len(history) >= 10, "%d track messages in the last seconds" % len(history))
    if not history:
        return
    tolerance = scene.TRACK_TOLERANCE_M
    for o in scene.OBSTACLES:
        fx, fy = o.front
        ids = []
        for entry in history:
            near = [i for i, (x, y) in entry.positions.items()
                    if math.hypot(x - fx, y - fy) < tolerance]
            ids.append(near[0] if near else None)
        run.check(all(i is not None for i in ids),
                  "a track within %.2f m of (%.2f, %.2f) in each of the last %d messages"
                  % (tolerance, fx, fy, len(ids)))
        run.check(len(set(ids)) == 1, "its id stays the same: %s" % sorted(set(map(str, ids))))


def scenario_tilt(run):
    """Stop the tilt service: grids go on and diagnostics report stale
    tilt; restart it: diagnostics report live tilt again."""
    tilt = run.start("tilt")
    run.start("obstacles")
    run.start("camera")
    watch = run.probe(60)
    run.check(run.wait_for(watch, LIVE_TILT, 30) is not None, "diagnostics report live tilt")
    # SIGTERM: the scenario is about losing the tilt stream, and a clean stop
    # lets the shared-memory check at the end hold.
    tilt.stop(signal.SIGTERM)
    mark = watch.line_count()
    run.check(run.wait_for(watch, STALE_TILT, 6, mark) is not None,
              "after stopping the tilt service diagnostics warn of stale tilt")
    mark = watch.line_count()
    run.check(run.wait_good_grids(watch, 5, 20, mark),
              "grids go on without tilt and still mark the obstacles and the floor")
    run.start("tilt")
    mark = watch.line_count()
    run.check(run.wait_for(watch, LIVE_TILT, 8, mark) is not None,
              "after restarting the tilt service compensation resumes (live)")


def scenario_restart(run):
    """Restart the obstacle service, stop the camera, and a probe that joins
    afterwards still receives the last grid (transient local)."""
    run.start("tilt")
    obstacles = run.start("obstacles")
    camera = run.start("camera")
    watch = run.probe(20)
    run.check(run.wait_good_grids(watch, 3, 30), "grids arrive")
    run.check(obstacles.stop() == 0, "the obstacle service stops with status 0 on SIGTERM")
    run.start("obstacles")
    mark = watch.line_count()
    run.check(run.wait_for(watch, r"^GRID", 20, mark) is not None,
              "the restarted obstacle service publishes grids")
    time.sleep(1)
    camera.stop()
    time.sleep(1.5)  # no new grids from now on
    late = run.probe(10, ["--max-grids", "1"])
    line = run.wait_for(late, r"^GRID", 10)
    run.check(line is not None, "a subscriber that joins afterwards receives the last grid")
    run.check(line is not None and probe.parse_line(line).good,
              "and that grid marks the obstacles and the floor: %s" % line)


def scenario_cyclone(run):
    """A Cyclone DDS reader receives the live grid."""
    for name in ("tilt", "obstacles", "camera"):
        run.start(name)
    peer = run.spawn("cyclone", [run.bin("tests/interop/xhmap_cyclone_peer"), "recv-grid",
                                 "--domain", str(run.domain), "--topic", "rt/obstacles/grid",
                                 "--live", "1", "--count", "3", "--timeout", "40"])
    status = peer.wait(60)
    run.check(status == 0 and
              any(l.startswith("OK OccupancyGrid 80x80 live") for l in peer.lines()),
              "a Cyclone DDS reader receives the live 80x80 grid")


# A ROS 2 stereo pipeline on rmw_cyclonedds: 640x480 32FC1 at 30 Hz, over
# UDP (no shared memory across vendors), each frame a burst of ~20 datagrams.
CYCLONE_FRAMES = 150
CYCLONE_RATE_HZ = 30
MIN_DELIVERY = 0.95


def obstacle_frames(watch):
    """The obstacle service's frame count in its last diagnostics, or None."""
    reports = probe.diags(watch.lines(), "xhmap_obstacles")
    return reports[-1].number("frames") if reports else None


def scenario_cyclone_rate(run):
    """A Cyclone DDS writer sends disparity at 30 Hz: the obstacle service
    makes a grid of at least 95 % of the frames."""
    run.start("obstacles")
    watch = run.probe(90)
    if not run.check(run.wait_for(watch, r"^DIAG name=xhmap_obstacles ", 30) is not None,
                     "the obstacle service reports diagnostics"):
        return
    before = obstacle_frames(watch)
    sender = run.spawn("cyclone", [run.bin("tests/interop/xhmap_cyclone_peer"), "send-disparity",
                                   "--domain", str(run.domain), "--topic", "rt/stereo/disparity",
                                   "--rate", str(CYCLONE_RATE_HZ), "--count",
                                   str(CYCLONE_FRAMES), "--timeout", "30"])
    status = sender.wait(60)
    run.check(status == 0 and any(l.startswith("WROTE ") for l in sender.lines()),
              "the Cyclone writer sent %d frames at %d Hz: %s"
              % (CYCLONE_FRAMES, CYCLONE_RATE_HZ, sender.lines()[-1:]))
    # Diagnostics come once a second: the first one that starts after the
    # last frame counts all of them.
    mark = watch.line_count()
    run.wait_for(watch, r"^DIAG name=xhmap_obstacles ", 5, mark)
    run.wait_for(watch, r"^DIAG name=xhmap_obstacles ", 5, watch.line_count())
    made = obstacle_frames(watch) - before
    print("DELIVERY cyclone %d Hz: %d frames sent, %d grids made (%.1f %%)"
          % (CYCLONE_RATE_HZ, CYCLONE_FRAMES, made, 100.0 * made / CYCLONE_FRAMES), flush=True)
    run.check(made >= MIN_DELIVERY * CYCLONE_FRAMES,
              "at least %.0f %% of the frames became grids" % (100 * MIN_DELIVERY))
    run.check(made <= CYCLONE_FRAMES, "no more grids than frames")
