#!/usr/bin/env python3
"""Tests of xhmap-record, read back with an independent MCAP reader
(read_mcap.mjs: the npm packages @mcap/core, @mcap/support, @foxglove/rosmsg
and @foxglove/rosmsg2-serialization, installed here by scripts/setup.sh).

  services   records the running camera, tilt and obstacle services (the
             test configurations of tests/services) four times at once:
             zstd stopped by SIGINT, lz4 by --duration, none by SIGTERM,
             and zstd with 1 MiB chunks killed with SIGKILL. Each complete
             file has messages on every default topic and decodes with its
             own schemas; the recorded grids equal what a probe received
             (size, resolution, cell counts) and so do the disparity frames
             (serialized size, image size, f, t); the killed recording is a
             readable prefix of complete chunks.
  detect     xhmap-detect on a recording of the services (detect_scenario.py).
  arguments  a bad argument exits 2 with a message naming it; so does an
             output file that cannot be created.
  replay     runs the demo services and records /stereo/disparity,
             /tilt/imu and /obstacles/grid for REPLAY_RECORD_S seconds;
             then, on a new domain, a fresh obstacle service, the tilt
             service and the camera playing that file (source mcap), and a
             recorder of the replay's /obstacles/grid. Every replayed grid
             whose frame also gave a grid live must equal that grid cell for
             cell (matched by header stamp: the replay keeps the recorded
             stamps). Frames stamped before the file's first IMU sample are
             left out: the sample they were paired with live came before
             the recording started, so the file cannot hold it. These files
             are read with xhmap_test_mcap_messages (McapReader).
             Then the camera again with step: three lines on its standard
             input publish the recording's first three frames, and the end
             of the input ends it.
  bad_recordings  a missing file, a file that is not MCAP and a recording
             without the topic make the camera and the tilt service exit 2
             with a message naming the key and the file.

usage: PYTHONPATH=tests/support run_record.py --bin BUILD_DIR --config DIR
           --profiles FILE --scenario NAME
Every process started is stopped at the end, also on failure, SIGTERM or
Ctrl-C; the recordings are written to a temporary folder that is removed.
Exit 0 pass, 1 fail.
"""
import os
import re
import signal
import struct
import subprocess
import sys
import tempfile
import time

from xhmap_testing.arguments import services_parser
from xhmap_testing.domains import random_domain
from xhmap_testing.grid_records import compare_by_stamp, fields, probe_grids
from xhmap_testing.outcome import Failure, check, check_refused, run_case
from xhmap_testing.process import Process, exit_on_signals
from xhmap_testing.services import Services, dds_env

from detect_scenario import scenario_detect

RECORDER = "clients/record/xhmap-record"
HERE = os.path.dirname(os.path.abspath(__file__))
READER = os.path.join(HERE, "read_mcap.mjs")
DEFAULT_TOPICS = ("/stereo/disparity", "/tilt/imu", "/obstacles/grid", "/obstacles/tracks",
                  "/diagnostics")
RECORD_S = 4.0
DUMP = "tests/record/xhmap_test_mcap_messages"
CAMERA = "services/camera/xhmap-camera"
STEPS = 3
REPLAY_RECORD_S = 10.0
# The replay's own grids must cover at least this share of the live ones.
MIN_SHARE = 0.5


def read(path, prefix=False):
    """Runs the reader on 'path'; (exit status, output lines)."""
    if not os.path.isdir(os.path.join(HERE, "node_modules", "@mcap", "core")):
        raise Failure("the npm reader is not installed in %s (scripts/setup.sh installs it)" % HERE)
    argv = ["node", READER] + (["--prefix"] if prefix else []) + [path]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=120)
    return done.returncode, (done.stdout + done.stderr).splitlines()


def channel_counts(lines):
    return {fields(l)["topic"]: int(fields(l)["messages"]) for l in lines if l.startswith("CHANNEL")}


def check_recording(path, what):
    """The reader accepts the whole file and finds every default topic;
    returns its output lines."""
    status, lines = read(path)
    check(status == 0 and any(l.startswith("OK decoded=") for l in lines),
          "%s: the reader accepts the file and decodes every message (%s)"
          % (what, "; ".join(l for l in lines if l.startswith(("FILE", "OK", "FAIL")))[:600]))
    counts = channel_counts(lines)
    check(all(counts.get(t, 0) > 0 for t in DEFAULT_TOPICS),
          "%s: messages on every default topic %s" % (what, counts))
    return lines


def compare(recorded, received, keys, what):
    """Records of the reader and of the probe with the same stamp agree on 'keys'."""
    ok, said = compare_by_stamp(recorded, received, keys)
    check(ok, "%s: %s" % (what, said))


def scenario_services(args, folder):
    domain = random_domain()
    print("run_record: services on domain %d" % domain, flush=True)
    with Services(args.bin, args.config, domain, dds_env(args.profiles)) as run:
        for name in ("tilt", "obstacles", "camera"):
            run.start(name)
        probe = run.probe(60, extra=["--cells", "--disparity"])
        check(probe.wait_for(r"^GRID ", 30) is not None, "the services publish grids")

        def recorder(name, extra):
            path = os.path.join(folder, name + ".mcap")
            argv = [run.bin(RECORDER), "--output", path, "--domain", str(domain)] + extra
            return path, run.spawn("record_" + name, argv)

        zstd_path, zstd = recorder("zstd", [])
        lz4_path, lz4 = recorder("lz4", ["--compression", "lz4", "--duration", str(RECORD_S)])
        none_path, none = recorder("none", ["--compression", "none"])
        kill_path, killed = recorder("killed", ["--chunk-size", str(1 << 20)])
        for p in (zstd, lz4, none, killed):
            check(p.wait_for(r"recording .* into ", 10) is not None, "%s starts" % p.name)
        time.sleep(RECORD_S)
        killed.stop(signal.SIGKILL)
        check(zstd.stop(signal.SIGINT) == 0, "SIGINT ends the zstd recording with status 0")
        check(none.stop(signal.SIGTERM) == 0, "SIGTERM ends the uncompressed recording with status 0")
        check(lz4.wait(10) == 0, "the lz4 recording ends after --duration with status 0")
        progress = [l for l in zstd.lines() if re.search(r"\d+ messages, [\d.]+ MB written", l)]
        check(len(progress) >= RECORD_S - 1, "progress once a second: %s" % progress[-1:])
        probe_lines = probe.lines()

    zstd_lines = check_recording(zstd_path, "zstd, SIGINT")
    check_recording(lz4_path, "lz4, --duration")
    check_recording(none_path, "none, SIGTERM")
    compare([fields(l) for l in zstd_lines if l.startswith("GRID ")], probe_grids(probe_lines),
            ("size", "resolution", "unknown", "free", "occupied"), "grids")
    compare([fields(l) for l in zstd_lines if l.startswith("DISPARITY ")],
            [fields(l) for l in probe_lines if l.startswith("DISPARITY ")],
            ("bytes", "size", "f", "t"), "disparity frames")
    for line in zstd_lines:
        if line.startswith(("FILE", "CHANNEL", "OK")):
            print("  reader| " + line)

    status, lines = read(kill_path, prefix=True)
    prefix = next((fields(l) for l in lines if l.startswith("PREFIX")), {})
    counts = channel_counts(lines)
    check(status == 0 and int(prefix.get("chunks", 0)) >= 2 and sum(counts.values()) > 0,
          "SIGKILL: the reader reads the complete chunks of the cut file: %s %s"
          % (prefix, counts))


def scenario_arguments(args, folder):
    env = dds_env(args.profiles)
    recorder = os.path.join(args.bin, RECORDER)
    output = os.path.join(folder, "x.mcap")
    cases = [
        (["--output", output, "/no/such/topic"], "/no/such/topic"),
        (["--output", output, "--compression", "gzip"], "--compression"),
        (["--output", output, "--duration", "-1"], "--duration"),
        (["--output", output, "--chunk-size", "10"], "--chunk-size"),
        (["--duration", "1"], "--output"),
        (["--output", os.path.join(folder, "missing", "x.mcap")],
         os.path.join(folder, "missing", "x.mcap")),
        (["--output", folder], folder),
    ]
    check_refused([recorder], cases, env, "record")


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
    print("run_record: live services on domain %d" % domain, flush=True)
    with Services(args.bin, args.config, domain, dds_env(args.profiles)) as run:
        for name in ("tilt", "obstacles", "camera"):
            run.start(name)
        recorder = record(run, domain, live_path,
                          ["/stereo/disparity", "/tilt/imu", "/obstacles/grid"])
        time.sleep(REPLAY_RECORD_S)
        check(recorder.stop(signal.SIGINT) == 0, "the live recording ends with status 0")
    live = dump(args, live_path)
    check(len(live["GRID"]) >= REPLAY_RECORD_S * 5 and len(live["IMU"]) > 0,
          "live: %d grids, %d frames, %d IMU samples recorded"
          % (len(live["GRID"]), len(live["DISPARITY"]), len(live["IMU"])))

    replay_path = os.path.join(folder, "replay.mcap")
    camera_config, tilt_config = replay_configs(folder, live_path)
    domain = random_domain()
    print("run_record: replay on domain %d" % domain, flush=True)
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
        check(camera.wait(REPLAY_RECORD_S + 30) == 0, "the camera replay ends with status 0 at the file's end")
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
    print("run_record: %d grids live, %d replayed; compared %d, matched %d; left out %d before the "
          "first IMU sample, %d with no live grid" % (len(live["GRID"]), len(replayed["GRID"]),
                                                      compared, matched, before_tilt, not_live),
          flush=True)
    check(compared >= MIN_SHARE * len(live["GRID"]),
          "the replay gives grids for at least %d%% of the live ones" % (100 * MIN_SHARE))
    check(matched == compared, "every replayed grid equals the live one cell for cell%s"
          % ("; differ: %s" % differ[:2] if differ else ""))

    # Stepping: one frame per line on standard input; its end ends the replay.
    step_path = os.path.join(folder, "stepped.mcap")
    camera_config, _ = replay_configs(folder, live_path, extra_camera="      step: true\n")
    domain = random_domain()
    print("run_record: stepping on domain %d" % domain, flush=True)
    with Services(args.bin, args.config, domain, dds_env(args.profiles)) as run:
        recorder = record(run, domain, step_path, ["/stereo/disparity"])
        camera = Process([run.bin(CAMERA), "--config", camera_config, "--domain", str(domain)],
                         env=run.env, name="camera_step", input_pipe=True)
        run.procs.append(camera)
        check(camera.wait_for(r"one message per line", 30) is not None,
              "the stepped camera finds its reader")
        time.sleep(1.0)  # the recorder's side of the match
        for _ in range(STEPS):
            camera.send("\n")
            time.sleep(0.3)
        time.sleep(1.0)  # no frame without a line
        camera.close_input()
        check(camera.wait(10) == 0, "the end of standard input ends the stepped replay with 0")
        check(recorder.stop(signal.SIGINT) == 0, "the stepped recording ends with status 0")
    stepped = [f["stamp"] for f in dump(args, step_path)["DISPARITY"]]
    first = [f["stamp"] for f in live["DISPARITY"][:STEPS]]
    check(stepped == first, "%d lines published the recording's first %d frames: %s"
          % (STEPS, STEPS, stepped))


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


def scenario_bad_recordings(args, folder):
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

SCENARIOS = {"services": scenario_services, "arguments": scenario_arguments,
             "detect": scenario_detect, "replay": scenario_replay,
             "bad_recordings": scenario_bad_recordings}


def main():
    parser = services_parser(__doc__)
    parser.add_argument("--scenario", required=True, choices=sorted(SCENARIOS))
    args = parser.parse_args()
    exit_on_signals()
    with tempfile.TemporaryDirectory(prefix="xhmap_record_") as folder:
        return run_case("record " + args.scenario, lambda: SCENARIOS[args.scenario](args, folder))


if __name__ == "__main__":
    sys.exit(main())
