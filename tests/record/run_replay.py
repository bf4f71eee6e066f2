#!/usr/bin/env python3
"""Replay of a recording through the camera's and the tilt service's mcap
sources.

  replay     runs the demo services (the configurations of tests/services)
             and records /stereo/disparity, /tilt/imu and /obstacles/grid
             for RECORD_S seconds; then, on a new domain, a fresh obstacle
             service, the tilt service and the camera playing that file
             (source mcap), and a recorder of the replay's /obstacles/grid.
             Every replayed grid whose frame also gave a grid live must
             equal that grid cell for cell (matched by header stamp: the
             replay keeps the recorded stamps). Frames stamped before the
             file's first IMU sample are left out: the sample they were
             paired with live came before the recording started, so the
             file cannot hold it.
  bad_files  a missing file, a file that is not MCAP and a recording
             without the topic make the camera and the tilt service exit 2
             with a message naming the file.

Both files are read with xhmap_test_mcap_messages (McapReader).

usage: PYTHONPATH=tests/support run_replay.py --bin BUILD_DIR --config DIR
           --profiles FILE --scenario NAME
Every process started is stopped at the end, also on failure, SIGTERM or
Ctrl-C; files go to a temporary folder that is removed. Exit 0 pass, 1 fail.
"""
import argparse
import os
import re
import signal
import struct
import subprocess
import sys
import tempfile
import time

from xhmap_testing.domains import random_domain
from xhmap_testing.outcome import Failure, run_case
from xhmap_testing.process import exit_on_signals
from xhmap_testing.services import Services, dds_env

RECORDER = "clients/record/xhmap-record"
DUMP = "tests/record/xhmap_test_mcap_messages"
RECORD_S = 10.0
# The replay's own grids must cover at least this share of the live ones.
MIN_SHARE = 0.5


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what, flush=True)
    if not ok:
        raise Failure(what)


def fields(line):
    return dict(re.findall(r"(\w+)=(\S+)", line))


def dump(args, path):
    """The GRID, DISPARITY and IMU lines of a recording, as dicts by kind."""
    done = subprocess.run([os.path.join(args.bin, DUMP), path], capture_output=True, text=True,
                          timeout=120)
    check(done.returncode == 0, "%s reads (%s)" % (os.path.basename(path), done.stderr.strip()))
    out = {"GRID": [], "DISPARITY": [], "IMU": [], "END": []}
    for line in done.stdout.splitlines():
        kind = line.split(" ", 1)[0]
        if kind in out:
            out[kind].append(fields(line))
    return out


def stamp_ns(text):
    sec, nsec = text.split(".")
    return int(sec) * 10**9 + int(nsec)


def write_config(folder, name, text):
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def replay_configs(folder, recording, extra_camera="", extra_tilt=""):
    camera = write_config(folder, "camera_replay.yaml",
                          "dds:\n  transport: localhost\n"
                          "camera:\n  source:\n    type: mcap\n    mcap:\n"
                          "      path: %s\n%s" % (recording, extra_camera))
    tilt = write_config(folder, "tilt_replay.yaml",
                        "dds:\n  transport: localhost\n"
                        "tilt:\n  source: mcap\n  mcap:\n    path: %s\n%s" % (recording, extra_tilt))
    return camera, tilt


def record(run, domain, path, topics):
    p = run.spawn("record_" + os.path.basename(path),
                  [run.bin(RECORDER), "--output", path, "--domain", str(domain)] + topics)
    check(p.wait_for(r"recording .* into ", 15) is not None, "%s starts" % p.name)
    return p


def scenario_replay(args, folder):
    live_path = os.path.join(folder, "live.mcap")
    domain = random_domain()
    print("run_replay: live services on domain %d" % domain, flush=True)
    with Services(args.bin, args.config, domain, dds_env(args.profiles)) as run:
        for name in ("tilt", "obstacles", "camera"):
            run.start(name)
        recorder = record(run, domain, live_path,
                          ["/stereo/disparity", "/tilt/imu", "/obstacles/grid"])
        time.sleep(RECORD_S)
        check(recorder.stop(signal.SIGINT) == 0, "the live recording ends with status 0")
    live = dump(args, live_path)
    check(len(live["GRID"]) >= RECORD_S * 5 and len(live["IMU"]) > 0,
          "live: %d grids, %d frames, %d IMU samples recorded"
          % (len(live["GRID"]), len(live["DISPARITY"]), len(live["IMU"])))

    replay_path = os.path.join(folder, "replay.mcap")
    camera_config, tilt_config = replay_configs(folder, live_path)
    domain = random_domain()
    print("run_replay: replay on domain %d" % domain, flush=True)
    with Services(args.bin, args.config, domain, dds_env(args.profiles)) as run:
        run.start("obstacles")
        recorder = record(run, domain, replay_path, ["/obstacles/grid"])
        tilt = run.start("tilt", tilt_config)
        # The tilt stream starts no later than the frames: a frame then
        # finds every sample up to its stamp, as it did live.
        check(tilt.wait_for(r"the recording starts at", 30) is not None,
              "the tilt replay finds its reader and starts")
        camera = run.start("camera", camera_config)
        check(camera.wait_for(r"the recording starts at", 30) is not None,
              "the camera replay finds its reader and starts")
        check(camera.wait(RECORD_S + 30) == 0, "the camera replay ends with status 0 at the file's end")
        check(tilt.wait(15) == 0, "the tilt replay ends with status 0 at the file's end")
        time.sleep(1.0)  # the last grids reach the recorder
        check(recorder.stop(signal.SIGINT) == 0, "the replay recording ends with status 0")
        finished = [l for l in camera.lines() if "replay finished" in l]
        print("  camera| " + "; ".join(finished), flush=True)
    replayed = dump(args, replay_path)

    first_imu = min(stamp_ns(s["stamp"]) for s in live["IMU"])
    live_grids = {g["stamp"]: g for g in live["GRID"]}
    keys = ("size", "resolution", "origin", "cells", "unknown", "free", "occupied")
    compared, matched, before_tilt, not_live, differ = 0, 0, 0, 0, []
    for g in replayed["GRID"]:
        if stamp_ns(g["stamp"]) < first_imu:
            before_tilt += 1
            continue
        if g["stamp"] not in live_grids:
            not_live += 1  # live, the obstacle service dropped this frame for a newer one
            continue
        compared += 1
        want = live_grids[g["stamp"]]
        if all(g[k] == want[k] for k in keys):
            matched += 1
        else:
            differ.append((g, want))
    print("run_replay: %d grids live, %d replayed; compared %d, matched %d; left out %d before the "
          "first IMU sample, %d with no live grid" % (len(live["GRID"]), len(replayed["GRID"]),
                                                      compared, matched, before_tilt, not_live),
          flush=True)
    check(compared >= MIN_SHARE * len(live["GRID"]),
          "the replay gives grids for at least %d%% of the live ones" % (100 * MIN_SHARE))
    check(matched == compared, "every replayed grid equals the live one cell for cell%s"
          % ("; differ: %s" % differ[:2] if differ else ""))


def mcap_record(opcode, content):
    return struct.pack("<BQ", opcode, len(content)) + content


def mcap_string(text):
    data = text.encode()
    return struct.pack("<I", len(data)) + data


def write_imu_only_recording(path):
    """A small valid MCAP file with one message on /tilt/imu only."""
    magic = b"\x89MCAP0\r\n"
    out = magic + mcap_record(0x01, mcap_string("ros2") + mcap_string("test"))
    out += mcap_record(0x03, struct.pack("<H", 1) + mcap_string("sensor_msgs/msg/Imu")
                       + mcap_string("ros2msg") + mcap_string(""))
    out += mcap_record(0x04, struct.pack("<HH", 1, 1) + mcap_string("/tilt/imu")
                       + mcap_string("cdr") + struct.pack("<I", 0))
    out += mcap_record(0x05, struct.pack("<HIQQ", 1, 0, 1, 1) + b"\x00\x01\x00\x00")
    out += mcap_record(0x0F, struct.pack("<I", 0))
    out += mcap_record(0x02, struct.pack("<QQI", 0, 0, 0)) + magic
    with open(path, "wb") as f:
        f.write(out)


def scenario_bad_files(args, folder):
    env = dds_env(args.profiles)
    domain = random_domain()
    missing = os.path.join(folder, "missing.mcap")
    garbage = write_config(folder, "garbage.mcap", "not a recording\n")
    imu_only = os.path.join(folder, "imu_only.mcap")
    write_imu_only_recording(imu_only)
    cases = [
        ("camera", missing, "camera.source.mcap.path", "cannot open"),
        ("camera", garbage, "camera.source.mcap.path", "no MCAP magic"),
        ("camera", imu_only, "camera.source.mcap.topic",
         "has no message on topic '/stereo/disparity' (it has: /tilt/imu)"),
        ("tilt", missing, "tilt.mcap.path", "cannot open"),
        ("tilt", garbage, "tilt.mcap.path", "no MCAP magic"),
    ]
    programs = {"camera": "services/camera/xhmap-camera", "tilt": "services/tilt/xhmap-tilt"}
    for service, path, key, why in cases:
        camera_config, tilt_config = replay_configs(folder, path)
        config = camera_config if service == "camera" else tilt_config
        done = subprocess.run([os.path.join(args.bin, programs[service]), "--config", config,
                               "--domain", str(domain)], env=env, capture_output=True, text=True,
                              timeout=60)
        message = done.stderr.strip()
        check(done.returncode == 2 and key in message and path in message and why in message,
              "%s with %s: exit %d (want 2), message names %s and the file: %s"
              % (service, os.path.basename(path), done.returncode, key, message[:300]))


SCENARIOS = {"replay": scenario_replay, "bad_files": scenario_bad_files}


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", required=True, help="build folder")
    parser.add_argument("--config", required=True, help="folder of the service configurations")
    parser.add_argument("--profiles", required=True, help="Fast DDS XML profiles")
    parser.add_argument("--scenario", required=True, choices=sorted(SCENARIOS))
    args = parser.parse_args()
    exit_on_signals()
    with tempfile.TemporaryDirectory(prefix="xhmap_replay_") as folder:
        return run_case("replay " + args.scenario, lambda: SCENARIOS[args.scenario](args, folder))


if __name__ == "__main__":
    sys.exit(main())
