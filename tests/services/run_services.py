#!/usr/bin/env python3
"""Multi-process tests of the xhmap services.

Starts xhmap-camera, xhmap-tilt and xhmap-obstacles as separate processes on
a random DDS domain (localhost-only transport), watches them with
xhmap_service_probe and checks one scenario:

  grid        the grid marks each obstacle occupied and the floor free; a
              track sits at each obstacle and keeps its id
  tilt        stop the tilt service: grids go on and diagnostics report stale
              tilt; restart it: diagnostics report live tilt again
  restart     restart the obstacle service, stop the camera, and a probe that
              joins afterwards still receives the last grid (transient local)
  cyclone     a Cyclone DDS reader receives the live grid
  hostile     malformed disparity and IMU samples are counted on diagnostics
              and good frames keep being served
  calibrate   xhmap-obstacles --calibrate on an empty floor writes a floor band
              that matches the exact line of the scene

usage: run_services.py --bin BUILD_DIR --config DIR --scenario NAME
Prints the processes' output on failure. Exit 0 pass, 1 fail.
"""
import argparse
import math
import os
import random
import re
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


class Proc:
    """A child process whose output lines are collected."""

    def __init__(self, name, argv, env):
        self.name = name
        self.argv = argv
        self.lines = []
        self.lock = threading.Lock()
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
            self.p.send_signal(sig)
            try:
                self.p.wait(timeout)
            except subprocess.TimeoutExpired:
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
        self.shm_before = self.shm_files()
        print("run_services: scenario %s on domain %d" % (args.scenario, self.domain))

    @staticmethod
    def shm_files():
        """Fast DDS shared-memory files present now."""
        if not os.path.isdir("/dev/shm"):
            return set()
        return {f for f in os.listdir("/dev/shm") if f.startswith("fastrtps_")}

    def bin(self, rel):
        return os.path.join(self.args.bin, rel)

    def start(self, name):
        b, c, d = self.bin, self.args.config, str(self.domain)
        commands = {
            "camera": [b("services/camera/xhmap-camera"), "--config", c + "/camera.yaml",
                       "--domain", d],
            "tilt": [b("services/tilt/xhmap-tilt"), "--config", c + "/tilt.yaml", "--domain", d],
            "obstacles": [b("services/obstacle/xhmap-obstacles"), "--config",
                          c + "/obstacle.yaml", "--domain", d],
        }
        p = Proc(name, commands[name], self.env)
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
            if p.name in ("camera", "tilt", "obstacles") and rc not in (0, -9, None):
                self.check(False, "%s exited with status %s on SIGTERM" % (p.name, rc))
        time.sleep(0.5)
        leftovers = sorted(self.shm_files() - self.shm_before)
        self.check(not leftovers, "no shared-memory files left after a clean stop %s"
                   % (leftovers or ""))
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
              is not None, "after killing the tilt service diagnostics warn of stale tilt")
    mark2 = len(probe.snapshot())
    run.check(wait_good_grids(run, probe, 5, 20, mark2),
              "grids go on without tilt and still mark the obstacles and the floor")
    run.start("tilt")
    mark3 = len(probe.snapshot())
    run.check(run.wait_for(probe, r"DIAG name=xhmap_obstacles .*tilt=live", 8, mark3)
              is not None, "after restarting the tilt service compensation resumes (live)")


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


# The exact floor line of the scene camera (f 486 px, B 0.12 m, height 0.6 m,
# pitch 0.1 rad) at d = 9 px: v = cy - f tan(pitch) + d h / (B cos(pitch)).
EXACT_BASE_ROW = 239.5 - 486.0 * math.tan(0.1) + 9.0 * 0.6 / (0.12 * math.cos(0.1))
EXACT_INCREMENT = 0.6 / (0.12 * math.cos(0.1))


def scenario_calibrate(run):
    folder = tempfile.mkdtemp(prefix="xhmap_calibrate_")
    output = os.path.join(folder, "floor.yaml")
    root = os.path.abspath(os.path.join(run.args.config, "..", ".."))
    scene = os.path.join(root, "config", "scenes", "empty_floor.yaml")
    pipeline = os.path.join(root, "config", "pipeline.yaml")
    with open(os.path.join(folder, "camera.yaml"), "w") as f:
        f.write("dds: {transport: localhost}\ncamera:\n  rate_hz: 10.0\n  source:\n"
                "    type: scene\n    scene: {file: %s, mode: stereo_pair}\n" % scene)
    with open(os.path.join(folder, "obstacle.yaml"), "w") as f:
        f.write("dds: {transport: localhost}\nobstacle:\n  pipeline_file: %s\n"
                "  calibration: {frames: 10, output: %s, min_disparity_px: 9, "
                "max_disparity_px: 40}\n" % (pipeline, output))
    run.args.config, tests_config = folder, run.args.config
    run.start("camera")
    run.args.config = tests_config
    cal = Proc("calibrate", [run.bin("services/obstacle/xhmap-obstacles"), "--config",
                             os.path.join(folder, "obstacle.yaml"), "--domain", str(run.domain),
                             "--calibrate", "10"], run.env)
    run.procs.append(cal)
    try:
        cal.p.wait(60)
    except subprocess.TimeoutExpired:
        pass
    cal.reader.join(2)
    run.check(cal.p.returncode == 0, "--calibrate 10 finished with status 0")
    text = open(output).read() if os.path.exists(output) else ""
    base = re.search(r"base_row_px: ([-\d.]+)", text)
    inc = re.search(r"increment_rows_per_px: ([-\d.]+)", text)
    run.check(base is not None and abs(float(base.group(1)) - EXACT_BASE_ROW) < 1.0,
              "calibrated base row %s is within 1 row of the exact %.2f"
              % (base.group(1) if base else "?", EXACT_BASE_ROW))
    run.check(inc is not None and abs(float(inc.group(1)) - EXACT_INCREMENT) < 0.1,
              "calibrated increment %s is within 0.1 of the exact %.3f rows/px"
              % (inc.group(1) if inc else "?", EXACT_INCREMENT))


SCENARIOS = {"calibrate": scenario_calibrate, "grid": scenario_grid, "tilt": scenario_tilt, "restart": scenario_restart,
             "cyclone": scenario_cyclone, "hostile": scenario_hostile}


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
