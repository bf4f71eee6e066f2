"""The frames the services state: a reader that joins the running camera
and tilt services late (Fast DDS, then Cyclone DDS) still gets the camera's
and the IMU's static transforms on rt/tf_static (transient local), with the
frame ids and the mountings of the configuration, and the Imu carries the
configured frame id."""
import math
import os
import re
import time

TF_LINE = re.compile(r"^TF parent=(\S+) child=(\S+) t=(\S+) q=(\S+)$")
# Mounting of tests/services/static_scene.yaml, which camera.yaml renders.
HEIGHT_M = 0.6
PITCH_RAD = 0.1
# The optical rotation as tf2 writes rpy (-pi/2, 0, -pi/2), w positive.
OPTICAL_Q = (-0.5, 0.5, -0.5, 0.5)
# mounting.xyz_m of tests/services/tilt.yaml; the IMU has base_link's axes.
IMU_XYZ_M = [0.05, -0.01, 0.62]
IDENTITY_Q = [0.0, 0.0, 0.0, 1.0]
TOLERANCE = 1e-6


def configured_imu_frame(config_dir):
    with open(os.path.join(config_dir, "tilt.yaml")) as f:
        m = re.search(r"^\s*frame_id:\s*(\S+)", f.read(), re.M)
    return m.group(1) if m else None


def numbers(text):
    return [float(v) for v in text.split(",")]


def close(a, b):
    return len(a) == len(b) and all(abs(x - y) <= TOLERANCE for x, y in zip(a, b))


def parse_transforms(lines):
    """(parent, child) -> (translation, quaternion) of the TF lines."""
    transforms = {}
    for line in lines:
        m = TF_LINE.match(line)
        if m:
            transforms[(m.group(1), m.group(2))] = (numbers(m.group(3)), numbers(m.group(4)))
    return transforms


def check_cyclone_reader(run):
    """A Cyclone DDS reader joining late gets the same transforms."""
    peer = run.spawn("cyclone", [run.bin("tests/interop/xhmap_cyclone_peer"), "recv-tf",
                                 "--domain", str(run.domain), "--topic", "rt/tf_static",
                                 "--count", "2", "--timeout", "20"])
    status = peer.wait(30)
    got = parse_transforms(peer.lines())
    mount = got.get(("base_link", "camera_link"))
    optical = got.get(("camera_link", "camera_left_optical_frame"))
    expected = [0.0, math.sin(PITCH_RAD / 2), 0.0, math.cos(PITCH_RAD / 2)]
    imu = got.get(("base_link", configured_imu_frame(run.config_dir)))
    run.check(status == 0 and len(got) == 3 and mount is not None and optical is not None and
              close(mount[0], [0.0, 0.0, HEIGHT_M]) and close(mount[1], expected) and
              close(optical[1], OPTICAL_Q) and imu is not None and close(imu[0], IMU_XYZ_M),
              "a late Cyclone DDS reader gets the same three transforms: %s" % sorted(got))


def scenario_frames(run):
    run.start("tilt")
    camera = run.start("camera")
    run.check(run.wait_for(camera, r"^xhmap-camera: synthetic scene", 30) is not None,
              "the camera service runs")
    # Well after the one write of the static transforms.
    time.sleep(2.0)
    probe = run.spawn("frames_probe", [run.bin("tests/services/xhmap_frames_probe"), "--domain",
                                       str(run.domain), "--duration", "20"])
    # It ends once it has seen both, or after its 20 s.
    run.check(probe.wait(25) == 0, "the probe ends with status 0")
    transforms = parse_transforms(probe.lines())
    imu_frame = configured_imu_frame(run.config_dir)
    run.check(set(transforms) == {("base_link", "camera_link"),
                                  ("camera_link", "camera_left_optical_frame"),
                                  ("base_link", imu_frame)},
              "a late reader of rt/tf_static gets base_link -> camera_link -> "
              "camera_left_optical_frame and base_link -> %s: %s" % (imu_frame, sorted(transforms)))
    imu = transforms.get(("base_link", imu_frame))
    if imu:
        run.check(close(imu[0], IMU_XYZ_M) and close(imu[1], IDENTITY_Q),
                  "the IMU sits at %s with base_link's axes: t=%s q=%s"
                  % (IMU_XYZ_M, imu[0], imu[1]))
    mount = transforms.get(("base_link", "camera_link"))
    if mount:
        expected = [0.0, math.sin(PITCH_RAD / 2), 0.0, math.cos(PITCH_RAD / 2)]
        run.check(close(mount[0], [0.0, 0.0, HEIGHT_M]) and close(mount[1], expected),
                  "camera_link sits %.2f m up, pitched %.2f rad nose down: t=%s q=%s"
                  % (HEIGHT_M, PITCH_RAD, mount[0], mount[1]))
    optical = transforms.get(("camera_link", "camera_left_optical_frame"))
    if optical:
        run.check(close(optical[0], [0.0, 0.0, 0.0]) and close(optical[1], OPTICAL_Q),
                  "the optical frame has the REP-103 rotation: t=%s q=%s"
                  % (optical[0], optical[1]))
    check_cyclone_reader(run)
    wanted = configured_imu_frame(run.config_dir)
    line = next((l for l in probe.lines() if l.startswith("IMU ")), None)
    run.check(wanted is not None and line == "IMU frame=%s" % wanted,
              "the Imu's frame id is the configured %s: %s" % (wanted, line))
