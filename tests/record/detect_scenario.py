"""The detect scenario of run_record.py: xhmap-detect on a recording of the
running services.

The camera, tilt and obstacle services (the test configurations of
tests/services) run, xhmap-record records /stereo/disparity and /tilt/imu
(uncompressed), and xhmap-detect runs on the file with the obstacle
service's test configuration. It must exit 0 with one output set (grid,
XH-map, floor overlay, cells) per recorded disparity message, counted here
from the file's records; in the last frames a confirmed track sits at each
of the scene's obstacles and the grid holds an occupied cell in each
obstacle's disc. A copy cut off in the middle of a record (what a killed
recorder leaves) runs its complete frames and says it was cut.
"""
import csv
import math
import os
import struct

from xhmap_testing import scene
from xhmap_testing.domains import random_domain
from xhmap_testing.outcome import check
from xhmap_testing.process import run
from xhmap_testing.services import Services, dds_env

RECORDER = "clients/record/xhmap-record"
DETECT = "services/obstacle/xhmap-detect"
RECORD_S = 4.0
# The grid of config/pipeline.yaml: 0.1 m cells, 80 x 80 from (0, -4) m.
RESOLUTION_M = 0.1
ORIGIN_M = (0.0, -4.0)
OCCUPIED_MIN = 65  # services/common/grid/cell_values.h kOccupancyObstacleMin
LAST_FRAMES = 5


def message_counts(path):
    """Messages per topic of an uncompressed MCAP file, read record by
    record (opcodes of the MCAP specification: 0x04 Channel, 0x05 Message,
    0x06 Chunk)."""
    with open(path, "rb") as f:
        data = f.read()
    check(data[:8] == b"\x89MCAP0\r\n", "%s starts with the MCAP magic" % path)
    topics, counts, compressions = {}, {}, set()

    def records(buf, at, end):
        while at + 9 <= end:
            opcode, length = struct.unpack_from("<BQ", buf, at)
            body = at + 9
            if body + length > end:
                return
            yield opcode, body, length
            at = body + length

    def take(buf, start, end):
        for opcode, body, length in records(buf, start, end):
            if opcode == 0x04:
                channel, _schema, topic_len = struct.unpack_from("<HHI", buf, body)
                topics[channel] = buf[body + 8:body + 8 + topic_len].decode()
            elif opcode == 0x05:
                (channel,) = struct.unpack_from("<H", buf, body)
                topic = topics.get(channel, "?")
                counts[topic] = counts.get(topic, 0) + 1
            elif opcode == 0x06:
                (name_len,) = struct.unpack_from("<I", buf, body + 28)
                compressions.add(buf[body + 32:body + 32 + name_len])
                if name_len:
                    continue
                (size,) = struct.unpack_from("<Q", buf, body + 32)
                take(buf, body + 40, body + 40 + size)

    take(data, 8, len(data))
    check(compressions <= {b""}, "the recording's chunks are uncompressed: %s" % compressions)
    return counts


def read_pgm(path):
    """(width, height, bytes) of a binary 8-bit PGM as OpenCV writes it."""
    with open(path, "rb") as f:
        data = f.read()
    fields, at = [], 0
    while len(fields) < 4:
        while data[at:at + 1].isspace():
            at += 1
        start = at
        while not data[at:at + 1].isspace():
            at += 1
        fields.append(data[start:at])
    check(fields[0] == b"P5" and fields[3] == b"255", "%s is an 8-bit PGM" % path)
    width, height = int(fields[1]), int(fields[2])
    return width, height, data[at + 1:at + 1 + width * height]


def occupied_in_disc(cells_path, centre, radius):
    width, height, cells = read_pgm(cells_path)
    for row in range(height):
        for col in range(width):
            x = ORIGIN_M[0] + (col + 0.5) * RESOLUTION_M
            y = ORIGIN_M[1] + (row + 0.5) * RESOLUTION_M
            value = cells[row * width + col]
            if value != 255 and value >= OCCUPIED_MIN and \
                    math.hypot(x - centre[0], y - centre[1]) <= radius:
                return True
    return False


def detect(args, recording, out):
    argv = [os.path.join(args.bin, DETECT), "--config", os.path.join(args.config, "obstacle.yaml"),
            "--summary", "--output", out, recording]
    return run(argv, 120, name="detect")


def scenario_detect(args, folder):
    domain = random_domain()
    print("run_record: detect, services on domain %d" % domain, flush=True)
    path = os.path.join(folder, "run.mcap")
    with Services(args.bin, args.config, domain, dds_env(args.profiles)) as services:
        for name in ("tilt", "obstacles", "camera"):
            services.start(name)
        probe = services.probe(30)
        check(probe.wait_for(r"^GRID ", 30) is not None, "the services publish grids")
        recorder = services.spawn("record", [
            services.bin(RECORDER), "--output", path, "--domain", str(domain), "--compression",
            "none", "--duration", str(RECORD_S), "/stereo/disparity", "/tilt/imu"])
        check(recorder.wait_for(r"recording .* into ", 10) is not None, "the recorder starts")
        check(recorder.wait(RECORD_S + 15) == 0, "the recording ends after --duration with 0")

    counts = message_counts(path)
    frames = counts.get("/stereo/disparity", 0)
    check(frames >= 10 and counts.get("/tilt/imu", 0) > 0,
          "the recording holds disparity frames and IMU samples: %s" % counts)

    out = os.path.join(folder, "out")
    p = detect(args, path, out)
    check(p.returncode == 0, "xhmap-detect exits 0 on the recording\n" + p.describe())
    check("frames: %d" % frames in p.lines(),
          "it ran all %d recorded frames: %s" % (frames, [l for l in p.lines() if ":" in l]))
    missing = [f for i in range(frames) for kind in ("grid.png", "xhmap.png", "floor.png",
                                                     "cells.pgm")
               for f in ["frame_%06d_%s" % (i, kind)] if not os.path.isfile(os.path.join(out, f))]
    check(not missing and not os.path.exists(os.path.join(out, "frame_%06d_grid.png" % frames)),
          "one output set per recorded frame (missing: %s)" % missing[:5])

    with open(os.path.join(out, "obstacles.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    last = range(frames - LAST_FRAMES, frames)
    for o in scene.OBSTACLES:
        for i in last:
            near = [r for r in rows if int(r["frame"]) == i and r["kind"] == "track" and
                    math.hypot(float(r["x_m"]) - o.front[0],
                               float(r["y_m"]) - o.front[1]) < scene.TRACK_TOLERANCE_M]
            check(near, "frame %d: a track within %.2f m of the %s's front (%.2f, %.2f)"
                  % (i, scene.TRACK_TOLERANCE_M, o.name, o.front[0], o.front[1]))
        cells = os.path.join(out, "frame_%06d_cells.pgm" % (frames - 1))
        check(occupied_in_disc(cells, o.centre, o.radius),
              "last frame: an occupied cell within %.2f m of the %s (%.2f, %.2f)"
              % (o.radius, o.name, o.centre[0], o.centre[1]))

    cut = os.path.join(folder, "cut.mcap")
    with open(path, "rb") as f, open(cut, "wb") as g:
        g.write(f.read()[:os.path.getsize(path) // 2])
    p = detect(args, cut, os.path.join(folder, "cut_out"))
    said = "\n".join(p.lines())
    check(p.returncode == 0 and "cut off" in said,
          "a recording cut in half runs its complete frames and says so\n" + p.describe())
