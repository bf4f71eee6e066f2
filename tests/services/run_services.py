#!/usr/bin/env python3
"""Multi-process tests of the xhmap services.

Starts xhmap-camera, xhmap-tilt and xhmap-obstacles as separate processes on
a random DDS domain (localhost-only transport), watches them with
xhmap_service_probe and checks one scenario:

  grid        the grid marks each obstacle occupied and the floor free; a
              track sits at each obstacle and keeps its id
  tilt        stop the tilt service: grids go on and diagnostics report stale
              tilt; restart it: diagnostics report live tilt again
  tilt_kill   the same with SIGKILL, then past the killed participant's lease:
              grids and diagnostics keep flowing; only the killed process's
              shared-memory files may remain, and they are removed
  tilt_kill_rolled
              tilt_kill with the camera rolled 4 degrees: compensation stops
              with the tilt (the floor shows as obstacles) and resumes with it
  restart     restart the obstacle service, stop the camera, and a probe that
              joins afterwards still receives the last grid (transient local)
  cyclone     a Cyclone DDS reader receives the live grid
  hostile     malformed disparity and IMU samples are counted on diagnostics
              and good frames keep being served
  kill_cycle  SIGKILL camera, tilt and obstacles in turn, 10 kills, each restarted
              1 s later: grids resume (tilt: live on the next diagnostics),
              recovery times are printed against the 1 s target (RECOVERY
              line), past the leases grids keep flowing, a late probe gets
              the last grid, and no shared-memory file a killed process
              owned remains
  calibrate   xhmap-obstacles --calibrate on an empty floor writes a floor band
              that matches the exact line of the scene, with the tilt recorded
              as level without a tilt stream and as measured with one

usage: run_services.py --bin BUILD_DIR --config DIR --scenario NAME
Prints the processes' output on failure. Exit 0 pass, 1 fail.
"""
import argparse
import math
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

# Ground truth of tests/services/static_scene.yaml in base_link [m]:
# footprint centre, and the point a track sits on (the visible front).
OBSTACLES = [
    {"centre": (2.2, 0.5), "radius": 0.45, "front": (2.05, 0.5)},
    {"centre": (3.2, -1.5), "radius": 0.45, "front": (3.1, -1.5)},
    {"centre": (4.5, -0.3), "radius": 0.4, "front": (4.35, -0.3)},
    {"centre": (5.8, 2.0), "radius": 0.45, "front": (5.6, 2.0)},
]
FREE = [(1.8, 0.0), (3.0, -0.3), (2.6, -1.5)]
TRACK_TOLERANCE_M = 0.4


# Fast DDS's files in /dev/shm: segments and ports ("fastrtps_...") and the
# named semaphores guarding the ports ("sem.fastrtps_port<N>_mutex").
SHM_PREFIXES = ("fastrtps_", "sem.fastrtps_")


def shm_files():
    """Fast DDS shared-memory files present now."""
    if not os.path.isdir("/dev/shm"):
        return set()
    return {f for f in os.listdir("/dev/shm") if f.startswith(SHM_PREFIXES)}


def shm_files_of(pid):
    """Fast DDS shared-memory files process 'pid' has open or mapped."""
    files = set()
    try:
        for fd in os.listdir("/proc/%d/fd" % pid):
            try:
                files.add(os.readlink("/proc/%d/fd/%s" % (pid, fd)))
            except OSError:
                pass
        with open("/proc/%d/maps" % pid) as maps:
            for line in maps:
                fields = line.split(None, 5)
                if len(fields) == 6:
                    files.add(fields[5].strip())
    except OSError:
        return set()
    return {os.path.basename(f) for f in files
            if f.startswith("/dev/shm/") and os.path.basename(f).startswith(SHM_PREFIXES)}


def shm_files_in_use():
    """Fast DDS shared-memory files any readable process has open or mapped."""
    used = set()
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            used |= shm_files_of(int(entry))
    return used


def domain_port_files(names, domain):
    """The shared-memory port files of 'domain' among 'names' (Fast DDS
    numbers the ports of domain D from 7400 + 250 D, 250 of them)."""
    base = 7400 + 250 * domain
    out = set()
    for name in names:
        m = re.match(r"(?:sem\.)?fastrtps_port(\d+)", name)
        if m and base <= int(m.group(1)) < base + 250:
            out.add(name)
    return out


class Proc:
    """A child process whose output lines are collected."""

    def __init__(self, name, argv, env):
        self.name = name
        self.argv = argv
        self.lines = []
        self.lock = threading.Lock()
        self.shm = set()     # its shared-memory files when it was stopped
        self.sent = None     # the signal stop() sent
        self.forced = False  # it ignored that signal and was killed
        self.p = subprocess.Popen(argv, env=env, stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True, start_new_session=True)
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for line in self.p.stdout:
            with self.lock:
                self.lines.append(line.rstrip("\n"))

    def snapshot(self):
        with self.lock:
            return list(self.lines)

    def stop(self, sig=signal.SIGTERM, timeout=10):
        if self.p.poll() is None:
            self.shm = shm_files_of(self.p.pid)
            self.sent = sig
            self.p.send_signal(sig)
            try:
                self.p.wait(timeout)
            except subprocess.TimeoutExpired:
                self.forced = True
                self.p.kill()
                self.p.wait()
        self.reader.join(2)
        return self.p.returncode


class Run:
    def __init__(self, args):
        self.args = args
        self.domain = args.domain or random.randint(1, 200)
        self.env = dict(os.environ)
        self.env["FASTRTPS_DEFAULT_PROFILES_FILE"] = args.profiles
        self.env["ROS_LOCALHOST_ONLY"] = "1"
        self.env["CYCLONEDDS_URI"] = args.cyclone_config or ""
        self.procs = []
        self.failed = False
        # Shared-memory files a SIGKILLed service held: it cannot remove
        # them, so the clean-stop check accounts for them (see finish).
        self.killed_shm = set()
        self.shm_before = shm_files()
        # Files this run's processes have held, sampled while they run.
        self.seen_shm = set()
        self.sampling = True
        self.sampler = threading.Thread(target=self._sample_shm, daemon=True)
        self.sampler.start()
        print("run_services: scenario %s on domain %d" % (args.scenario, self.domain))

    def _sample_shm(self):
        while self.sampling:
            for p in list(self.procs):
                if p.p.poll() is None:
                    self.seen_shm |= shm_files_of(p.p.pid)
            time.sleep(0.2)

    def bin(self, rel):
        return os.path.join(self.args.bin, rel)

    def start(self, name, config=None):
        """Starts a service with a configuration file of the configuration
        folder (default: the service's own)."""
        programs = {"camera": ("services/camera/xhmap-camera", "camera.yaml"),
                    "tilt": ("services/tilt/xhmap-tilt", "tilt.yaml"),
                    "obstacles": ("services/obstacle/xhmap-obstacles", "obstacle.yaml")}
        program, default_config = programs[name]
        config = os.path.join(self.args.config, config or default_config)
        p = Proc(name, [self.bin(program), "--config", config, "--domain", str(self.domain)],
                 self.env)
        self.procs.append(p)
        return p

    def probe(self, duration, extra=()):
        argv = [self.bin("tests/services/xhmap_service_probe"), "--domain", str(self.domain),
                "--duration", str(duration)]
        for o in OBSTACLES:
            argv += ["--occupied", "%g,%g,%g" % (o["centre"][0], o["centre"][1], o["radius"])]
        for f in FREE:
            argv += ["--free", "%g,%g" % f]
        p = Proc("probe", argv + list(extra), self.env)
        self.procs.append(p)
        return p

    def check(self, ok, what):
        print(("PASS " if ok else "FAIL ") + what)
        if not ok:
            self.failed = True
        return ok

    def wait_for(self, proc, pattern, timeout, start=0):
        """First line of 'proc' after index 'start' matching 'pattern', or None."""
        deadline = time.time() + timeout
        regex = re.compile(pattern)
        while time.time() < deadline:
            lines = proc.snapshot()
            for line in lines[start:]:
                if regex.search(line):
                    return line
            time.sleep(0.1)
        return None

    def finish(self):
        for p in reversed(self.procs):
            rc = p.stop()
            if p.name not in ("camera", "tilt", "obstacles") or p.sent == signal.SIGKILL:
                continue
            if p.forced:
                self.check(False, "%s did not stop within 10 s of SIGTERM" % p.name)
            elif rc != 0:
                self.check(False, "%s exited with status %s on SIGTERM" % (p.name, rc))
        self.sampling = False
        self.sampler.join(2)
        time.sleep(0.5)
        # Only files of this run count: others may run DDS on this machine.
        ours = set().union(self.seen_shm, self.killed_shm, *(p.shm for p in self.procs))
        new = shm_files() - self.shm_before
        leftovers = (new & ours) | domain_port_files(new, self.domain)
        if self.killed_shm:
            # A SIGKILLed participant never releases its segment and its
            # ports, so those files may stay; every other file must go.
            # Those no live process still uses are removed here.
            others = sorted(leftovers - self.killed_shm)
            self.check(not others, "no shared-memory files left but the killed process's %s"
                       % (others or ""))
            left = leftovers & self.killed_shm
            unused = sorted(left - shm_files_in_use())
            for f in unused:
                try:
                    os.remove(os.path.join("/dev/shm", f))
                except OSError:
                    pass
            print("run_services: the killed process held %s; left behind %s; removed (no process "
                  "uses them) %s" % (" ".join(sorted(self.killed_shm)) or "none",
                                     " ".join(sorted(left)) or "none", " ".join(unused) or "none"))
        else:
            self.check(not leftovers, "no shared-memory files left after a clean stop %s"
                       % (sorted(leftovers) or ""))
        if self.failed:
            for p in self.procs:
                print("--- %s: %s" % (p.name, " ".join(p.argv)))
                for line in p.snapshot()[-60:]:
                    print("%s| %s" % (p.name, line))
        return 1 if self.failed else 0


GRID = re.compile(r"^GRID n=(\d+) .*occupied=(\d+)/(\d+) free=(\d+)/(\d+)")


def good_grids(lines):
    out = []
    for line in lines:
        m = GRID.match(line)
        if m:
            out.append(m.group(2) == m.group(3) and m.group(4) == m.group(5))
    return out


def wait_good_grids(run, probe, count, timeout, start=0):
    """True once 'count' grids in a row after line 'start' pass the
    occupied/free checks."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        g = good_grids(probe.snapshot()[start:])
        if len(g) >= count and all(g[-count:]):
            return True
        time.sleep(0.2)
    return False


def tracks(lines):
    """Per TRACKS line, a dict id -> (x, y)."""
    out = []
    for line in lines:
        if line.startswith("TRACKS "):
            entry = {}
            for item in line.split()[2:]:
                i, x, y = item.split(":")
                entry[int(i)] = (float(x), float(y))
            out.append(entry)
    return out


def scenario_grid(run):
    for name in ("tilt", "obstacles", "camera"):
        run.start(name)
    probe = run.probe(40)
    run.check(wait_good_grids(run, probe, 5, 30),
              "5 grids in a row mark all %d obstacles occupied and %d floor points free"
              % (len(OBSTACLES), len(FREE)))
    time.sleep(4)
    history = tracks(probe.snapshot())[-20:]
    run.check(len(history) >= 10, "%d track messages in the last seconds" % len(history))
    if not history:
        return
    for o in OBSTACLES:
        ids = []
        for entry in history:
            near = [i for i, p in entry.items()
                    if math.hypot(p[0] - o["front"][0], p[1] - o["front"][1]) < TRACK_TOLERANCE_M]
            ids.append(near[0] if near else None)
        run.check(all(i is not None for i in ids),
                  "a track within %.2f m of (%.2f, %.2f) in each of the last %d messages"
                  % (TRACK_TOLERANCE_M, o["front"][0], o["front"][1], len(ids)))
        run.check(len(set(ids)) == 1, "its id stays the same: %s" % sorted(set(map(str, ids))))


def scenario_tilt(run):
    tilt = run.start("tilt")
    run.start("obstacles")
    run.start("camera")
    probe = run.probe(60)
    run.check(run.wait_for(probe, r"DIAG name=xhmap_obstacles .*tilt=live", 30) is not None,
              "diagnostics report live tilt")
    # SIGTERM: the scenario is about losing the tilt stream, and a clean stop
    # lets the shared-memory check at the end hold.
    tilt.stop(signal.SIGTERM)
    mark = len(probe.snapshot())
    run.check(run.wait_for(probe, r"DIAG name=xhmap_obstacles level=1 tilt=stale", 6, mark)
              is not None, "after stopping the tilt service diagnostics warn of stale tilt")
    mark2 = len(probe.snapshot())
    run.check(wait_good_grids(run, probe, 5, 20, mark2),
              "grids go on without tilt and still mark the obstacles and the floor")
    run.start("tilt")
    mark3 = len(probe.snapshot())
    run.check(run.wait_for(probe, r"DIAG name=xhmap_obstacles .*tilt=live", 8, mark3)
              is not None, "after restarting the tilt service compensation resumes (live)")


DIAG_VALUE = re.compile(r" ([\w.]+)=(\S*)")


def diag_values(line):
    """The key=value pairs the probe prints after '|' on a DIAG line."""
    return dict(DIAG_VALUE.findall(line.split("|", 1)[1])) if line and "|" in line else {}


def diag_float(line, key):
    try:
        return float(diag_values(line).get(key, "nan"))
    except ValueError:
        return float("nan")


GRID_FIELDS = re.compile(r"^GRID n=(\d+) stamp=([\d.]+) occupied=(\d+)/(\d+) free=(\d+)/(\d+) "
                         r"size=\S+ outside=(\d+)")


def grid_records(lines):
    """Per GRID line: (stamp [s], obstacles and floor right, cells occupied
    outside the obstacles)."""
    out = []
    for line in lines:
        m = GRID_FIELDS.match(line)
        if m:
            out.append((float(m.group(2)), m.group(3) == m.group(4) and m.group(5) == m.group(6),
                        int(m.group(7))))
    return out


# Roll of tests/services/rolled_scene.yaml and tilt_rolled.yaml [deg].
ROLLED_SCENE_ROLL_DEG = 4.0
# Fast DDS's default participant lease [s]: a SIGKILLed participant is
# dropped by its peers when it runs out.
LEASE_DURATION_S = 20.0


def median(values):
    v = sorted(values)
    return v[len(v) // 2] if v else float("nan")


def check_grids_flow(run, records, seconds, what):
    """Grids kept coming during the last 'seconds': at least one per second,
    stamps increasing, no gap over 2 s."""
    stamps = [r[0] for r in records]
    gaps = [b - a for a, b in zip(stamps, stamps[1:])]
    run.check(len(stamps) >= seconds and all(g > 0 for g in gaps) and max(gaps or [0]) < 2.0,
              "%s: %d grids in %.0f s, stamps increasing, largest gap %.2f s"
              % (what, len(stamps), seconds, max(gaps or [0])))


# Tilt the shipped floor calibration (config/floor_calibration.yaml) was
# made at [deg]: what the obstacle service runs on when the tilt is stale.
CALIBRATED_ROLL_DEG = 0.0
CALIBRATED_PITCH_DEG = math.degrees(0.1)
# Pitch the tilt services of tilt.yaml and tilt_rolled.yaml report [deg].
MOUNTING_PITCH_DEG = 5.7296


def check_applied_tilt(run, line, roll_deg, pitch_deg, tolerance_deg, what):
    """The tilt the obstacle service's DIAG 'line' says it applied, and the
    roll compensation that gave (roll minus the calibrated roll)."""
    got = [diag_float(line, k) for k in ("roll_deg", "pitch_deg", "roll_compensation_deg")]
    want = [roll_deg, pitch_deg, roll_deg - CALIBRATED_ROLL_DEG]
    run.check(all(abs(g - w) <= tolerance_deg for g, w in zip(got, want)),
              "%s: roll %.3f, pitch %.3f, roll compensation %.3f deg (expected %.3f, %.3f, %.3f)"
              % tuple([what] + got + want))


def scenario_tilt_kill(run, rolled):
    """SIGKILL the tilt service mid-run and restart it. Level camera: the
    grids stay right on the calibrated tilt. Camera rolled 4 degrees: the
    roll compensation stops with the tilt (false floor obstacles appear) and
    resumes with it."""
    tilt_config = "tilt_rolled.yaml" if rolled else "tilt.yaml"
    tilt = run.start("tilt", tilt_config)
    run.start("obstacles")
    run.start("camera", "camera_rolled.yaml" if rolled else "camera.yaml")
    probe = run.probe(LEASE_DURATION_S + 60)
    live = r"DIAG name=xhmap_obstacles .*tilt=live"
    expected_deg = ROLLED_SCENE_ROLL_DEG if rolled else 0.0

    def last_diag(pattern, start):
        lines = [l for l in probe.snapshot()[start:] if re.search(pattern, l)]
        return lines[-1] if lines else None

    # Live tilt.
    run.check(run.wait_for(probe, live, 30) is not None, "diagnostics report live tilt")
    run.check(wait_good_grids(run, probe, 5, 30), "with live tilt 5 grids in a row mark the "
              "obstacles and the floor")
    mark = len(probe.snapshot())
    time.sleep(3)
    check_applied_tilt(run, last_diag(live, mark), expected_deg, MOUNTING_PITCH_DEG, 0.3,
                       "it applies the measured tilt")
    live_outside = median([r[2] for r in grid_records(probe.snapshot()[mark:])])

    # SIGKILL: no chance to leave the domain or release shared memory. Its
    # files are those it has open or mapped, and the semaphores of its ports.
    held = shm_files_of(tilt.p.pid)
    ports = {m.group(1) for m in (re.match(r"fastrtps_(port\d+)$", f) for f in held) if m}
    run.killed_shm = held | {"sem.fastrtps_%s_mutex" % port for port in ports}
    tilt.stop(signal.SIGKILL)
    killed_at = time.time()
    run.check(tilt.p.returncode == -signal.SIGKILL,
              "the tilt service is SIGKILLed (status %s)" % tilt.p.returncode)
    mark = len(probe.snapshot())
    stale = r"DIAG name=xhmap_obstacles level=1 tilt=stale"
    run.check(run.wait_for(probe, stale, 6, mark) is not None,
              "after the kill diagnostics warn of stale tilt")
    mark_stale = len(probe.snapshot())
    check_applied_tilt(run, last_diag(stale, mark), CALIBRATED_ROLL_DEG,
                       CALIBRATED_PITCH_DEG, 1e-3, "it applies the calibrated tilt")
    if rolled:
        time.sleep(6)
        records = grid_records(probe.snapshot()[mark_stale:])
        check_grids_flow(run, records, 6, "the obstacle service keeps publishing")
        stale_outside = median([r[2] for r in records])
        run.check(stale_outside >= live_outside + 50,
                  "uncompensated, the rolled floor shows as obstacles: median %s cells outside "
                  "the obstacles against %s with live tilt" % (stale_outside, live_outside))
    else:
        run.check(wait_good_grids(run, probe, 5, 20, mark_stale),
                  "grids go on without tilt and still mark the obstacles and the floor")
        time.sleep(3)
        check_grids_flow(run, grid_records(probe.snapshot()[mark_stale:]), 3,
                         "the obstacle service keeps publishing")

    # Restart while the killed participant is still within its lease.
    tilt = run.start("tilt", tilt_config)
    mark = len(probe.snapshot())
    run.check(run.wait_for(probe, live, 10, mark) is not None,
              "after restarting the tilt service diagnostics report live tilt again")
    run.check(wait_good_grids(run, probe, 5, 20, mark),
              "5 grids in a row mark the obstacles and the floor again")
    mark = len(probe.snapshot())
    time.sleep(3)
    check_applied_tilt(run, last_diag(live, mark), expected_deg, MOUNTING_PITCH_DEG, 0.3,
                       "compensation resumes with the measured tilt")
    if rolled:
        outside = median([r[2] for r in grid_records(probe.snapshot()[mark:])])
        run.check(outside <= live_outside + 10, "and the false floor obstacles are gone: median "
                  "%s cells outside the obstacles (%s before the kill)" % (outside, live_outside))

    # The killed participant's lease runs out: its peers drop it. Every
    # reader must keep receiving (a probe once went silent after a kill).
    time.sleep(max(0.0, killed_at + LEASE_DURATION_S + 3 - time.time()))
    mark = len(probe.snapshot())
    time.sleep(4)
    tail = probe.snapshot()[mark:]
    check_grids_flow(run, grid_records(tail), 4, "after the killed participant's lease, grids")
    senders = {m.group(1) for m in (re.match(r"DIAG name=(\S+)", l) for l in tail) if m}
    run.check({"xhmap_obstacles", "xhmap_camera", "xhmap_tilt"} <= senders,
              "and diagnostics of all three services: %s" % sorted(senders))
    run.check(last_diag(live, mark) is not None and last_diag(stale, mark) is None,
              "the tilt stays live")


def scenario_restart(run):
    run.start("tilt")
    obstacles = run.start("obstacles")
    camera = run.start("camera")
    probe = run.probe(20)
    run.check(wait_good_grids(run, probe, 3, 30), "grids arrive")
    run.check(obstacles.stop() == 0, "the obstacle service stops with status 0 on SIGTERM")
    run.start("obstacles")
    mark = len(probe.snapshot())
    run.check(run.wait_for(probe, r"^GRID", 20, mark) is not None,
              "the restarted obstacle service publishes grids")
    time.sleep(1)
    camera.stop()
    time.sleep(1.5)  # no new grids from now on
    late = run.probe(10, ["--max-grids", "1"])
    line = run.wait_for(late, r"^GRID", 10)
    run.check(line is not None, "a subscriber that joins afterwards receives the last grid")
    run.check(line is not None and all(good_grids([line])),
              "and that grid marks the obstacles and the floor: %s" % line)


def scenario_cyclone(run):
    for name in ("tilt", "obstacles", "camera"):
        run.start(name)
    peer = Proc("cyclone", [run.bin("tests/interop/xhmap_cyclone_peer"), "recv-grid", "--domain",
                            str(run.domain), "--topic", "rt/obstacles/grid", "--live", "1",
                            "--count", "3", "--timeout", "40"], run.env)
    run.procs.append(peer)
    peer.p.wait(60)
    peer.reader.join(2)
    run.check(peer.p.returncode == 0 and
              any(l.startswith("OK OccupancyGrid 80x80 live") for l in peer.snapshot()),
              "a Cyclone DDS reader receives the live 80x80 grid")


def scenario_hostile(run):
    for name in ("tilt", "obstacles", "camera"):
        run.start(name)
    probe = run.probe(40)
    run.check(wait_good_grids(run, probe, 3, 30), "grids arrive before the attack")
    bad = Proc("hostile", [run.bin("tests/dds/xhmap_fastdds_peer"), "send-bad", "--domain",
                           str(run.domain), "--topic", "rt/stereo/disparity", "--count", "20",
                           "--linger", "0.5"], run.env)
    run.procs.append(bad)
    bad.p.wait(60)
    bad.reader.join(2)
    run.check(bad.p.returncode == 0, "the hostile publisher sent its samples")
    mark = len(probe.snapshot())
    line = run.wait_for(probe, r"DIAG name=xhmap_obstacles level=1 .*bad=([1-9]\d*)", 5, mark)
    run.check(line is not None, "diagnostics count the bad samples: %s" % line)
    obstacles = [p for p in run.procs if p.name == "obstacles"][0]
    run.check(obstacles.p.poll() is None, "the obstacle service is still running")
    mark = len(probe.snapshot())
    run.check(wait_good_grids(run, probe, 5, 20, mark), "good frames are still served afterwards")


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


# What xhmap_raw_publisher sends, and the diagnostics key that must count
# it: (--type, --case, key). Every case is sent HOSTILE_REPEATS times.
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
# The memory the obstacle service may hold after an attack, over what it
# held before [kB]: tests/services/obstacle_limits.yaml allows 1024 x 1024
# frames (4 MiB), 2 queued in the reader, 2 kept by the service, one being
# reassembled, and 8 MiB for allocator slack.
HOSTILE_RSS_MARGIN_KB = 5 * 4096 + 8192


def scenario_hostile_bytes(run):
    """Bytes no conforming writer sends, from a raw publisher on the same
    domain: after each kind the obstacle service is alive, has counted it
    under its own key, still turns the camera's frames into right grids,
    and holds no more memory than its limits allow."""
    run.start("tilt")
    obstacles = run.start("obstacles", "obstacle_limits.yaml")
    run.start("camera")
    probe = run.probe(240)
    run.check(wait_good_grids(run, probe, 3, 30), "grids arrive before the attack")
    time.sleep(2)
    rss_before = rss_kb(obstacles.p.pid)
    counted = {}

    def last_diag():
        lines = [l for l in probe.snapshot() if l.startswith("DIAG name=xhmap_obstacles ")]
        return diag_values(lines[-1]) if lines else {}

    for kind, case, key in HOSTILE_CASES:
        what = "%s %s" % (kind, case)
        # "large": a valid 2048 x 2048 frame, over the 1024 x 1024 limit.
        size = ["--width", "2048", "--height", "2048"] if case == "large" else []
        lost_before = int(last_diag().get("samples_lost", "0"))
        resets_before = int(last_diag().get("reader_resets", "0"))
        sender = Proc("hostile_" + case, [run.bin("tests/dds/xhmap_raw_publisher"), "--domain",
                                          str(run.domain), "--type", kind, "--case",
                                          "good" if case == "large" else case, "--count",
                                          str(HOSTILE_REPEATS), "--rate", "10", "--linger", "1"]
                     + size, run.env)
        run.procs.append(sender)
        try:
            sender.p.wait(60)
        except subprocess.TimeoutExpired:
            sender.stop(signal.SIGKILL)
        sender.reader.join(2)
        run.check(sender.p.returncode == 0 and "SENT %d" % HOSTILE_REPEATS in sender.snapshot(),
                  "%s: the raw publisher sent %d samples" % (what, HOSTILE_REPEATS))
        want = counted.get(key, 0) + HOSTILE_REPEATS
        deadline = time.time() + 6
        got = -1
        while time.time() < deadline:
            got = int(last_diag().get(key, "0"))
            if got >= want:
                break
            time.sleep(0.2)
        counted[key] = got
        # IMU samples share a keep-last 5 history with the tilt service's
        # stream, which may push one out before it is taken: one of them
        # must arrive. A 256 MiB sample goes in 4000 fragments, and best
        # effort often loses one: then Fast DDS drops it as lost, or keeps
        # the incomplete buffer until the service makes its readers again.
        lost = int(last_diag().get("samples_lost", "0")) - lost_before
        resets = int(last_diag().get("reader_resets", "0")) - resets_before
        if case == "huge":
            run.check(got > want - HOSTILE_REPEATS or lost > 0 or resets > 0,
                      "%s: counted as %s (%d of %d), lost (%d) or reclaimed (%d reader resets)"
                      % (what, key, got - want + HOSTILE_REPEATS, HOSTILE_REPEATS, lost, resets))
        else:
            enough = want - HOSTILE_REPEATS + 1 if kind == "imu" else want
            run.check(got >= enough, "%s: counted as %s (%d, expected %d)" % (what, key, got, want))
        run.check(obstacles.p.poll() is None, "%s: the obstacle service is alive" % what)
        mark = len(probe.snapshot())
        run.check(wait_good_grids(run, probe, 2, 10, mark),
                  "%s: the camera's frames still give right grids" % what)
        # A huge sample that lost a fragment stays held, incomplete, until
        # the service, over limits.max_resident_mb, makes its readers again
        # (it looks once a second). Poll for that.
        deadline = time.time() + 5
        rss = rss_kb(obstacles.p.pid)
        while rss > rss_before + HOSTILE_RSS_MARGIN_KB and time.time() < deadline:
            time.sleep(0.2)
            rss = rss_kb(obstacles.p.pid)
        run.check(0 < rss <= rss_before + HOSTILE_RSS_MARGIN_KB,
                  "%s: resident memory %d kB (before the attack %d kB, bound %d kB)"
                  % (what, rss, rss_before, rss_before + HOSTILE_RSS_MARGIN_KB))
    values = last_diag()
    run.check(int(values.get("bad_samples.malformed", "0")) == counted["bad_disparity_malformed"] +
              counted["bad_imu_malformed"],
              "bad_samples.malformed is the sum over both topics: %s" %
              values.get("bad_samples.malformed"))


# The exact floor line of the scene camera (f 486 px, B 0.12 m, height 0.6 m,
# pitch 0.1 rad) at d = 9 px: v = cy - f tan(pitch) + d h / (B cos(pitch)).
EXACT_BASE_ROW = 239.5 - 486.0 * math.tan(0.1) + 9.0 * 0.6 / (0.12 * math.cos(0.1))
EXACT_INCREMENT = 0.6 / (0.12 * math.cos(0.1))


# Tilt the tilt service reports during the calibrate scenario [deg]: the
# empty-floor camera's pitch, and a roll as of an IMU mounted 3 degrees off
# the camera (the floor itself is level in the frames).
CALIBRATE_TILT_ROLL_DEG = 3.0
CALIBRATE_TILT_PITCH_DEG = 5.7296


def scenario_calibrate(run):
    """--calibrate twice on the empty floor: with no tilt stream (the tilt is
    recorded as level), then with the tilt service running (its tilt is)."""
    folder = tempfile.mkdtemp(prefix="xhmap_calibrate_")
    try:
        calibrate_in(run, folder)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def calibrate_in(run, folder):
    root = os.path.abspath(os.path.join(run.args.config, "..", ".."))
    scene = os.path.join(root, "config", "scenes", "empty_floor.yaml")
    pipeline = os.path.join(root, "config", "pipeline.yaml")
    with open(os.path.join(folder, "camera.yaml"), "w") as f:
        f.write("dds: {transport: localhost}\ncamera:\n  rate_hz: 10.0\n  source:\n"
                "    type: scene\n    scene: {file: %s, mode: stereo_pair}\n" % scene)
    with open(os.path.join(folder, "tilt.yaml"), "w") as f:
        f.write("dds: {transport: localhost}\ntilt:\n  rate_hz: 50\n  source: simulated\n"
                "  simulated:\n    roll: {offset_deg: %g, amplitude_deg: 0}\n"
                "    pitch: {offset_deg: %g, amplitude_deg: 0}\n    noise_deg: 0.05\n"
                "    seed: 5\n" % (CALIBRATE_TILT_ROLL_DEG, CALIBRATE_TILT_PITCH_DEG))
    run.start("camera", os.path.join(folder, "camera.yaml"))

    def calibrate(tag):
        """Runs --calibrate 10; returns (stdout lines, written YAML text)."""
        output = os.path.join(folder, tag + "_floor.yaml")
        config = os.path.join(folder, tag + "_obstacle.yaml")
        with open(config, "w") as f:
            f.write("dds: {transport: localhost}\nobstacle:\n  pipeline_file: %s\n"
                    "  calibration: {frames: 10, output: %s, min_disparity_px: 9, "
                    "max_disparity_px: 40}\n" % (pipeline, output))
        cal = Proc("calibrate_" + tag, [run.bin("services/obstacle/xhmap-obstacles"), "--config",
                                        config, "--domain", str(run.domain), "--calibrate",
                                        "10"], run.env)
        run.procs.append(cal)
        try:
            cal.p.wait(60)
        except subprocess.TimeoutExpired:
            pass
        cal.reader.join(2)
        run.check(cal.p.returncode == 0, "%s: --calibrate 10 finished with status 0" % tag)
        text = open(output).read() if os.path.exists(output) else ""
        base = re.search(r"base_row_px: ([-\d.]+)", text)
        inc = re.search(r"increment_rows_per_px: ([-\d.]+)", text)
        run.check(base is not None and abs(float(base.group(1)) - EXACT_BASE_ROW) < 1.0,
                  "%s: calibrated base row %s is within 1 row of the exact %.2f"
                  % (tag, base.group(1) if base else "?", EXACT_BASE_ROW))
        run.check(inc is not None and abs(float(inc.group(1)) - EXACT_INCREMENT) < 0.1,
                  "%s: calibrated increment %s is within 0.1 of the exact %.3f rows/px"
                  % (tag, inc.group(1) if inc else "?", EXACT_INCREMENT))
        return cal.snapshot(), text

    def recorded_tilt_deg(text):
        roll = re.search(r"^\s*roll_rad: (\S+)", text, re.M)
        pitch = re.search(r"^\s*pitch_rad: (\S+)", text, re.M)
        if not roll or not pitch:
            return float("nan"), float("nan")
        return math.degrees(float(roll.group(1))), math.degrees(float(pitch.group(1)))

    lines, text = calibrate("level")
    said = [l for l in lines if l.startswith("tilt at calibration:")]
    run.check(len(said) == 1 and "assumed level" in said[0],
              "no tilt stream: it says the tilt is assumed level: %s" % (said or "?"))
    roll, pitch = recorded_tilt_deg(text)
    run.check(roll == 0.0 and pitch == 0.0,
              "and records roll %.3f deg, pitch %.3f deg" % (roll, pitch))

    # Started together: --calibrate waits for the tilt stream to be
    # discovered, and skips frames older than its first sample.
    run.start("tilt", os.path.join(folder, "tilt.yaml"))
    lines, text = calibrate("imu")
    said = [l for l in lines if l.startswith("tilt at calibration:")]
    run.check(len(said) == 1 and "measured: mean IMU tilt of 10 of 10 frames" in said[0],
              "with the tilt service: it says the tilt is measured on all 10 frames: %s"
              % (said or "?"))
    roll, pitch = recorded_tilt_deg(text)
    run.check(abs(roll - CALIBRATE_TILT_ROLL_DEG) < 0.1 and
              abs(pitch - CALIBRATE_TILT_PITCH_DEG) < 0.1,
              "and records roll %.3f deg, pitch %.3f deg against the tilt service's %.3f, %.3f"
              % (roll, pitch, CALIBRATE_TILT_ROLL_DEG, CALIBRATE_TILT_PITCH_DEG))


# Kill and restart of every service (kill_cycle).

# The services killed in turn, and how many kills a run makes.
KILL_ORDER = ("camera", "tilt", "obstacles")
KILL_COUNT = 10
# How long a killed service stays dead before its restart [s]: as long as
# the peers' shared-memory watchdog period, so they have mostly noticed the
# death (healthy_check_timeout_ms 250 in the profiles).
DEAD_TIME_S = 1.0
# Restarted process start -> grids served again [s]: the target, reported
# as how many kills met it, and the limit each kill is checked against.
# Here, on 2 busy cores, recoveries took 0.2 to 3.3 s with Fast DDS's 3 s
# participant announcements, the slow ones waiting on the restarted
# participant learning of its peers; with the profiles' 250 ms, 0.15 to
# 0.55 s, the tilt service 1.0 to 1.15 s: its restart falls just after a
# diagnostics message, so live tilt shows on the next (see the RECOVERY line).
GRID_RECOVERY_TARGET_S = 1.0
GRID_RECOVERY_LIMIT_S = 5.0
# A restarted tilt service shows on the obstacle service's diagnostics,
# published once a second: one period more [s].
TILT_RECOVERY_EXTRA_S = 1.0

SEGMENT_LOCK = re.compile(r"(fastrtps_[0-9a-f]{16})_el$")
PORT_LOCK = re.compile(r"(fastrtps_port\d+)_(?:el|sl)$")


class TimedProc(Proc):
    """A Proc that also notes when each line arrived (time.monotonic())."""

    def __init__(self, name, argv, env):
        self.times = []
        Proc.__init__(self, name, argv, env)

    def _read(self):
        for line in self.p.stdout:
            with self.lock:
                self.lines.append(line.rstrip("\n"))
                self.times.append(time.monotonic())

    def timed(self, start=0):
        """(arrival time, line) of the lines after index 'start'."""
        with self.lock:
            return list(zip(self.times[start:], self.lines[start:]))


def timed_probe(run, duration):
    """run.probe with the arrival time of every line."""
    argv = [run.bin("tests/services/xhmap_service_probe"), "--domain", str(run.domain),
            "--duration", str(duration)]
    for o in OBSTACLES:
        argv += ["--occupied", "%g,%g,%g" % (o["centre"][0], o["centre"][1], o["radius"])]
    for f in FREE:
        argv += ["--free", "%g,%g" % f]
    p = TimedProc("probe", argv, run.env)
    run.procs.append(p)
    return p


def owned_shm_files(pid):
    """The Fast DDS shared-memory files process 'pid' owns, as name -> inode:
    those its open lock files stand for (a segment and its _el lock; a port,
    its lock and its mutex). The ports it only writes to are their readers'.
    Inodes tell a file from a later one of the same name (a restarted
    service may get the same port number)."""
    locks = {}
    try:
        fds = os.listdir("/proc/%d/fd" % pid)
    except OSError:
        return {}
    for fd in fds:
        try:
            target = os.readlink("/proc/%d/fd/%s" % (pid, fd))
            inode = os.stat("/proc/%d/fd/%s" % (pid, fd)).st_ino
        except OSError:
            continue
        if target.startswith("/dev/shm/"):
            locks[os.path.basename(target)] = inode
    owned = {}
    for name, inode in locks.items():
        segment, port = SEGMENT_LOCK.match(name), PORT_LOCK.match(name)
        if segment:
            owned[name] = inode
            owned[segment.group(1)] = shm_inode(segment.group(1))
        elif port:
            owned[name] = inode
            owned[port.group(1)] = shm_inode(port.group(1))
            owned["sem.%s_mutex" % port.group(1)] = shm_inode("sem.%s_mutex" % port.group(1))
    return {n: i for n, i in owned.items() if i is not None}


def shm_inode(name):
    try:
        return os.stat(os.path.join("/dev/shm", name)).st_ino
    except OSError:
        return None


def still_there(files):
    """The files of 'files' (name -> inode) that exist now, as the same file."""
    return sorted(n for n, i in files.items() if shm_inode(n) == i)


def grid_stamp(line):
    m = GRID_FIELDS.match(line)
    return float(m.group(2)) if m else None


def first_after(timed_lines, pattern, after_s=None):
    """(time, line) of the first of 'timed_lines' matching 'pattern' (and
    arriving after 'after_s'), or None."""
    regex = re.compile(pattern)
    for t, line in timed_lines:
        if regex.search(line) and (after_s is None or t > after_s):
            return t, line
    return None


def wait_recovery(probe, name, mark, started_s, last_stamp, timeout):
    """Seconds from 'started_s' (the restarted service's start) to what shows
    it serves again, or None: the obstacle service's first grid; for the
    camera the first grid newer than 'last_stamp'; for the tilt service the
    first grid after diagnostics report live tilt again."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        lines = probe.timed(mark)
        if name == "tilt":
            live = first_after(lines, r"^DIAG name=xhmap_obstacles .*tilt=live")
            grid = live and first_after(lines, r"^GRID ", live[0])
        elif name == "camera":
            grid = next(((t, l) for t, l in lines if (grid_stamp(l) or 0) > last_stamp), None)
        else:
            grid = first_after(lines, r"^GRID ")
        if grid:
            return grid[0] - started_s
        time.sleep(0.02)
    return None


def kill_and_restart(run, probe, services, name, owned):
    """SIGKILLs service 'name', starts it again DEAD_TIME_S later, checks that
    it recovers in time and that the killed process's own shared-memory
    files are gone. Returns the recovery time [s] or None."""
    victim = services[name]
    held = owned_shm_files(victim.p.pid)
    owned.update(held)
    # Everything it had open or mapped, with its ports' mutexes: what the
    # clean-stop check at the end may find left (see Run.finish).
    run.killed_shm |= set(held) | shm_files_of(victim.p.pid) | {
        "sem.%s_mutex" % f for f in shm_files_of(victim.p.pid) if re.match(r"fastrtps_port\d+$", f)}
    stamps = [s for s in map(grid_stamp, probe.snapshot()) if s is not None]
    victim.stop(signal.SIGKILL)
    run.check(victim.p.returncode == -signal.SIGKILL,
              "%s is SIGKILLed (status %s)" % (name, victim.p.returncode))
    mark = len(probe.snapshot())
    if name == "tilt":
        run.check(run.wait_for(probe, r"DIAG name=xhmap_obstacles level=1 tilt=stale", 6, mark)
                  is not None, "after the kill diagnostics warn of stale tilt")
    time.sleep(DEAD_TIME_S)
    mark = len(probe.snapshot())
    started = time.monotonic()
    services[name] = run.start(name)
    extra = TILT_RECOVERY_EXTRA_S if name == "tilt" else 0.0
    limit = GRID_RECOVERY_LIMIT_S + extra
    recovery = wait_recovery(probe, name, mark, started, max(stamps or [0.0]), 10)
    run.check(recovery is not None and recovery <= limit,
              "restarted %s: served again %s s after its start (target %.1f s, limit %.1f s)"
              % (name, "%.3f" % recovery if recovery is not None else "never",
                 GRID_RECOVERY_TARGET_S + extra, limit))
    run.check(wait_good_grids(run, probe, 3, 10, mark),
              "then 3 grids in a row mark the obstacles and the floor")
    # The restart removed, before creating its participant, what the killed
    # process owned (unless its peers did first); files a live process owns
    # again (a shared port) stay.
    live = {}
    for p in run.procs:
        if p.p.poll() is None:
            live.update(owned_shm_files(p.p.pid))
    left = [f for f in still_there(held) if live.get(f) != held[f]]
    said = run.wait_for(services[name], r"^removed stale Fast DDS shared-memory files", 1)
    run.check(held and not left, "the killed %s's %d own files are gone %s(restart: %s)"
              % (name, len(held), left or "", said.split(": ", 1)[1] if said else "nothing"))
    return recovery


def recovery_summary(recoveries):
    """'kills=N median=M worst=W s' over (service, recovery [s] or None)
    pairs, then the same per service."""
    def stats(values):
        got = sorted(v for v in values if v is not None)
        return "kills=%d median=%.3f worst=%s s" % (
            len(values), median(got), "%.3f" % got[-1] if len(got) == len(values) else "never")
    parts = [stats([r for _, r in recoveries])]
    for name in KILL_ORDER:
        mine = [r for n, r in recoveries if n == name]
        if mine:
            parts.append("%s %s (%s)" % (name, stats(mine),
                                          " ".join("%.3f" % r if r is not None else "-"
                                                   for r in mine)))
    return "; ".join(parts)


def scenario_kill_cycle(run):
    """KILL_COUNT SIGKILLs, cycling through camera, tilt and obstacles, each
    service restarted DEAD_TIME_S later: grids resume in time, the killed
    participants' leases run out without a reader going silent, a probe
    that joins late gets the last grid, and after a clean stop no
    shared-memory file of any killed process is left."""
    services = {name: run.start(name) for name in ("tilt", "obstacles", "camera")}
    probe = timed_probe(run, 170)
    run.check(wait_good_grids(run, probe, 5, 30), "grids arrive and mark the obstacles and the "
              "floor")
    run.check(run.wait_for(probe, r"DIAG name=xhmap_obstacles .*tilt=live", 10) is not None,
              "diagnostics report live tilt")
    owned = {}
    recoveries = []
    killed_at = time.monotonic()
    for k in range(KILL_COUNT):
        name = KILL_ORDER[k % len(KILL_ORDER)]
        recovery = kill_and_restart(run, probe, services, name, owned)
        killed_at = time.monotonic()
        recoveries.append((name, recovery))
        time.sleep(1.0)
    met = sum(1 for n, r in recoveries if r is not None and
              r <= GRID_RECOVERY_TARGET_S + (TILT_RECOVERY_EXTRA_S if n == "tilt" else 0.0))
    print("RECOVERY %s; %d of %d within the %.1f s target (tilt %.1f s)" % (
        recovery_summary(recoveries), met, len(recoveries), GRID_RECOVERY_TARGET_S,
        GRID_RECOVERY_TARGET_S + TILT_RECOVERY_EXTRA_S))

    # Past the last killed participant's lease every reader still receives.
    time.sleep(max(0.0, killed_at + LEASE_DURATION_S + 3 - time.monotonic()))
    mark = len(probe.snapshot())
    time.sleep(4)
    tail = probe.snapshot()[mark:]
    check_grids_flow(run, grid_records(tail), 4, "past the killed participants' leases, grids")
    senders = {m.group(1) for m in (re.match(r"DIAG name=(\S+)", l) for l in tail) if m}
    run.check({"xhmap_obstacles", "xhmap_camera", "xhmap_tilt"} <= senders,
              "and diagnostics of all three services: %s" % sorted(senders))

    # Transient local: with the camera stopped, a probe that joins gets the
    # last grid the restarted obstacle service published.
    services["camera"].stop()
    time.sleep(1.5)
    stamps = [s for s in map(grid_stamp, probe.snapshot()) if s is not None]
    late = run.probe(10, ["--max-grids", "1"])
    line = run.wait_for(late, r"^GRID", 10)
    run.check(line is not None and stamps and grid_stamp(line) == stamps[-1] and
              all(good_grids([line])),
              "a probe that joins afterwards receives the last grid (stamp %s): %s"
              % (stamps[-1] if stamps else "?", line))

    # A clean stop of everything: nothing the killed processes held remains.
    # The probes stop first. A port stays counted as used by every writer
    # that was SIGKILLed with it open, so Fast DDS leaves it when its last
    # live user closes it; a service removes such ports as it stops, once
    # no one else has them open, and a probe does not.
    for p in sorted(reversed(run.procs), key=lambda p: p.name != "probe"):
        p.stop()
    time.sleep(0.5)
    left = still_there(owned)
    run.check(bool(owned) and not left,
              "after the restarts and a clean stop no file of the %d killed processes remains "
              "(%d files, left: %s)" % (KILL_COUNT, len(owned), " ".join(left) or "none"))


SCENARIOS = {"calibrate": scenario_calibrate, "grid": scenario_grid, "tilt": scenario_tilt,
             "tilt_kill": lambda run: scenario_tilt_kill(run, rolled=False),
             "tilt_kill_rolled": lambda run: scenario_tilt_kill(run, rolled=True),
             "restart": scenario_restart,
             "cyclone": scenario_cyclone, "hostile": scenario_hostile,
             "hostile_bytes": scenario_hostile_bytes,
             "kill_cycle": scenario_kill_cycle}


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", required=True, help="build folder")
    parser.add_argument("--config", required=True, help="folder of the test configurations")
    parser.add_argument("--profiles", required=True, help="Fast DDS XML profiles")
    parser.add_argument("--cyclone-config", help="Cyclone DDS XML for the cyclone scenario")
    parser.add_argument("--scenario", required=True, choices=sorted(SCENARIOS))
    parser.add_argument("--domain", type=int)
    args = parser.parse_args()
    run = Run(args)
    try:
        SCENARIOS[args.scenario](run)
    finally:
        status = run.finish()
    print("run_services: %s" % ("FAIL" if status else "PASS"))
    return status


if __name__ == "__main__":
    sys.exit(main())
