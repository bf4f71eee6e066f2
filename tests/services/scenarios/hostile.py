"""Malformed samples on the services' topics (hostile, hostile_bytes): they
are counted on diagnostics and good frames keep being served."""
import signal
import time

from xhmap_testing import probe


def rss_kb(pid):
    """VmRSS of process 'pid' [kB], or -1 when it is gone."""
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return -1


def bad_samples_counted(line):
    """An obstacle service warning with a bad sample count above zero."""
    diag = probe.parse_line(line)
    return (isinstance(diag, probe.Diag) and diag.name == "xhmap_obstacles" and
            diag.level == 1 and bool(diag.bad_count))


def scenario_hostile(run):
    """Malformed disparity samples of a Fast DDS writer are counted on
    diagnostics and good frames keep being served."""
    for name in ("tilt", "obstacles", "camera"):
        run.start(name)
    watch = run.probe(40)
    run.check(run.wait_good_grids(watch, 3, 30), "grids arrive before the attack")
    bad = run.spawn("hostile", [run.bin("tests/dds/xhmap_fastdds_peer"), "send-bad", "--domain",
                                str(run.domain), "--topic", "rt/stereo/disparity", "--count",
                                "20", "--linger", "0.5"])
    run.check(bad.wait(60) == 0, "the hostile publisher sent its samples")
    mark = watch.line_count()
    line = run.wait_for(watch, bad_samples_counted, 5, mark)
    run.check(line is not None, "diagnostics count the bad samples: %s" % line)
    obstacles = [p for p in run.procs if p.name == "obstacles"][0]
    run.check(obstacles.running(), "the obstacle service is still running")
    mark = watch.line_count()
    run.check(run.wait_good_grids(watch, 5, 20, mark), "good frames are still served afterwards")


# What xhmap_raw_publisher sends, and the diagnostics key that must count
# it: (--type, --case, key). Every disparity case is sent HOSTILE_REPEATS
# times, every IMU case IMU_REPEATS times (see below).
HOSTILE_CASES = [
    ("disparity", "bad_bool", "bad_disparity_malformed"),
    ("disparity", "bad_bool3", "bad_disparity_malformed"),
    ("disparity", "bad_bool255", "bad_disparity_malformed"),
    ("disparity", "truncated", "bad_disparity_malformed"),
    ("disparity", "seq_overrun", "bad_disparity_malformed"),
    ("disparity", "bad_encapsulation", "bad_disparity_malformed"),
    ("disparity", "future", "bad_disparity_future_stamp"),
    ("disparity", "nan", "bad_disparity_geometry"),
    ("disparity", "inf", "bad_disparity_geometry"),
    ("disparity", "empty", "bad_disparity_dimensions"),
    ("disparity", "huge", "bad_disparity_oversized"),
    ("disparity", "large", "bad_disparity_oversized"),
    ("imu", "truncated", "bad_imu_malformed"),
    ("imu", "future", "bad_imu_future_stamp"),
    ("imu", "nan", "bad_imu_orientation"),
]
HOSTILE_REPEATS = 3
# IMU samples are best effort beside the tilt service's 50 Hz stream, and on
# loaded clean-clone runs all three of a case were lost twice (0 of 3 NaN,
# 0 of 3 future-stamped), with the publisher waiting a second after its
# match: 2 s of them at 10 Hz, of which at least one must be counted.
IMU_REPEATS = 20
# The memory the obstacle service may hold after an attack, over what it
# held before [kB]: tests/services/obstacle_limits.yaml allows 1024 x 1024
# frames (4 MiB), 2 queued in the reader, 2 kept by the service, one being
# reassembled, and 8 MiB for allocator slack.
HOSTILE_RSS_MARGIN_KB = 5 * 4096 + 8192
# Fast DDS reassembles a sample whole before the size check refuses it: the
# 2048 x 2048 frames (16 MiB) are allocated and freed, and glibc may keep
# that much in its heap afterwards (its mmap threshold rises to the size of
# a freed mapping, so the next large buffers come from the heap). From that
# case on the bound allows one such sample more [kB]. Measured here: 22 to
# 30 MiB over the memory before the attack after those frames.
LARGE_SAMPLE_KB = 2048 * 2048 * 4 // 1024


def scenario_hostile_bytes(run):
    """Bytes no conforming writer sends, from a raw publisher on the same
    domain: after each kind the obstacle service is alive, has counted it
    under its own key, still turns the camera's frames into right grids,
    and holds no more memory than its limits allow."""
    run.start("tilt")
    obstacles = run.start("obstacles", "obstacle_limits.yaml")
    run.start("camera")
    watch = run.probe(240)
    run.check(run.wait_good_grids(watch, 3, 30), "grids arrive before the attack")
    time.sleep(2)
    rss_before = rss_kb(obstacles.pid)
    bound_kb = rss_before + HOSTILE_RSS_MARGIN_KB
    counted = {}

    def last_diag():
        found = probe.diags(watch.lines(), "xhmap_obstacles")
        return found[-1].values if found else {}

    for kind, case, key in HOSTILE_CASES:
        what = "%s %s" % (kind, case)
        # "large": a valid 2048 x 2048 frame, over the 1024 x 1024 limit.
        size = ["--width", "2048", "--height", "2048"] if case == "large" else []
        repeats = IMU_REPEATS if kind == "imu" else HOSTILE_REPEATS
        lost_before = int(last_diag().get("samples_lost", "0"))
        resets_before = int(last_diag().get("reader_resets", "0"))
        sender = run.spawn("hostile_" + case, [
            run.bin("tests/dds/xhmap_raw_publisher"), "--domain", str(run.domain), "--type", kind,
            "--case", "good" if case == "large" else case, "--count", str(repeats),
            "--rate", "10", "--linger", "1"] + size)
        if sender.wait(60) is None:
            sender.stop(signal.SIGKILL)
        run.check(sender.returncode == 0 and "SENT %d" % repeats in sender.lines(),
                  "%s: the raw publisher sent %d samples" % (what, repeats))
        want = counted.get(key, 0) + repeats
        deadline = time.monotonic() + 6
        got = -1
        while time.monotonic() < deadline:
            got = int(last_diag().get(key, "0"))
            if got >= want:
                break
            time.sleep(0.2)
        counted[key] = got
        # IMU samples share the reader's history with the tilt service's
        # 50 Hz stream (it holds limits.max_queued_imu_samples, 50; with the
        # profile's 5 all three were once pushed out before the 10 Hz loop
        # took them), and on a loaded machine the service's reader may match
        # the new writer late (the publisher waits --settle, 1 s, for it):
        # at least one must arrive. A 256 MiB sample goes in 4000 fragments, and best
        # effort often loses one: then Fast DDS drops it as lost, or keeps
        # the incomplete buffer until the service makes its readers again.
        lost = int(last_diag().get("samples_lost", "0")) - lost_before
        resets = int(last_diag().get("reader_resets", "0")) - resets_before
        if case == "huge":
            run.check(got > want - repeats or lost > 0 or resets > 0,
                      "%s: counted as %s (%d of %d), lost (%d) or reclaimed (%d reader resets)"
                      % (what, key, got - want + repeats, repeats, lost, resets))
        else:
            # A sanitized service is slow enough that the camera's stream
            # may push a hostile disparity sample out of the keep-last
            # history before it is taken, as for IMU samples.
            shared = kind == "imu" or run.args.sanitized
            enough = want - repeats + 1 if shared else want
            run.check(enough <= got <= want,
                      "%s: counted as %s (%d, expected %d%s)"
                      % (what, key, got, want, " or at least %d" % enough if shared else ""))
        run.check(obstacles.running(), "%s: the obstacle service is alive" % what)
        mark = watch.line_count()
        run.check(run.wait_good_grids(watch, 2, 10, mark),
                  "%s: the camera's frames still give right grids" % what)
        if run.args.sanitized:
            continue  # ASan holds freed memory in quarantine: RSS is no bound
        # A huge sample that lost a fragment stays held, incomplete, until
        # the service, over limits.max_resident_mb, makes its readers again
        # (it looks once a second). Poll for that.
        deadline = time.monotonic() + 5
        rss = rss_kb(obstacles.pid)
        if case == "large":
            bound_kb += LARGE_SAMPLE_KB
        while rss > bound_kb and time.monotonic() < deadline:
            time.sleep(0.2)
            rss = rss_kb(obstacles.pid)
        run.check(0 < rss <= bound_kb,
                  "%s: resident memory %d kB (before the attack %d kB, bound %d kB)"
                  % (what, rss, rss_before, bound_kb))
    values = last_diag()
    run.check(int(values.get("bad_samples.malformed", "0")) == counted["bad_disparity_malformed"] +
              counted["bad_imu_malformed"],
              "bad_samples.malformed is the sum over both topics: %s" %
              values.get("bad_samples.malformed"))
