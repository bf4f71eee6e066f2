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

usage: PYTHONPATH=tests/support run_record.py --bin BUILD_DIR --config DIR
           --profiles FILE --scenario NAME
Every process started is stopped at the end, also on failure, SIGTERM or
Ctrl-C; the recordings are written to a temporary folder that is removed.
Exit 0 pass, 1 fail.
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

from xhmap_testing.domains import random_domain
from xhmap_testing.grid_records import compare_by_stamp, fields, probe_grids
from xhmap_testing.outcome import Failure, run_case
from xhmap_testing.process import Process, exit_on_signals
from xhmap_testing.services import Services, dds_env

from detect_scenario import scenario_detect

RECORDER = "clients/record/xhmap-record"
HERE = os.path.dirname(os.path.abspath(__file__))
READER = os.path.join(HERE, "read_mcap.mjs")
DEFAULT_TOPICS = ("/stereo/disparity", "/tilt/imu", "/obstacles/grid", "/obstacles/tracks",
                  "/diagnostics")
RECORD_S = 4.0


def read(path, prefix=False):
    """Runs the reader on 'path'; (exit status, output lines)."""
    if not os.path.isdir(os.path.join(HERE, "node_modules", "@mcap", "core")):
        raise Failure("the npm reader is not installed in %s (scripts/setup.sh installs it)" % HERE)
    argv = ["node", READER] + (["--prefix"] if prefix else []) + [path]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=120)
    return done.returncode, (done.stdout + done.stderr).splitlines()


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what, flush=True)
    if not ok:
        raise Failure(what)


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
    for extra, named in cases:
        with Process([recorder] + extra, env=env, name="record") as p:
            status = p.wait(20)
            said = " / ".join(p.lines())
        check(status == 2 and named in said,
              "%s: exit %s, message names %s: %s" % (" ".join(extra), status, named, said[:200]))


SCENARIOS = {"services": scenario_services, "arguments": scenario_arguments,
             "detect": scenario_detect}


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", required=True, help="build folder")
    parser.add_argument("--config", required=True, help="folder of the service configurations")
    parser.add_argument("--profiles", required=True, help="Fast DDS XML profiles")
    parser.add_argument("--scenario", required=True, choices=sorted(SCENARIOS))
    args = parser.parse_args()
    exit_on_signals()
    with tempfile.TemporaryDirectory(prefix="xhmap_record_") as folder:
        return run_case("record " + args.scenario, lambda: SCENARIOS[args.scenario](args, folder))


if __name__ == "__main__":
    sys.exit(main())
