"""xhmap-obstacles --calibrate on an empty floor (calibrate): the floor band
it writes matches the exact line of the scene, with the tilt recorded as
level without a tilt stream and as measured with one."""
import math
import os
import re
import shutil
import tempfile

from xhmap_testing import scene

# Tilt the tilt service reports during this scenario [deg]: the empty-floor
# camera's pitch, and a roll as of an IMU mounted 3 degrees off the camera
# (the floor itself is level in the frames).
CALIBRATE_TILT_ROLL_DEG = 3.0
CALIBRATE_TILT_PITCH_DEG = scene.TILT_PITCH_DEG
CALIBRATE_FRAMES = 10


def scenario_calibrate(run):
    """--calibrate twice on the empty floor: with no tilt stream (the tilt is
    recorded as level), then with the tilt service running (its tilt is)."""
    folder = tempfile.mkdtemp(prefix="xhmap_calibrate_")
    try:
        calibrate_in(run, folder)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def recorded_tilt_deg(text):
    """(roll, pitch) [deg] a written calibration records; nan when missing."""
    roll = re.search(r"^\s*roll_rad: (\S+)", text, re.M)
    pitch = re.search(r"^\s*pitch_rad: (\S+)", text, re.M)
    if not roll or not pitch:
        return float("nan"), float("nan")
    return math.degrees(float(roll.group(1))), math.degrees(float(pitch.group(1)))


def calibrate(run, folder, pipeline, tag):
    """Runs --calibrate; returns (its output lines, the written YAML text)."""
    output = os.path.join(folder, tag + "_floor.yaml")
    config = os.path.join(folder, tag + "_obstacle.yaml")
    with open(config, "w") as f:
        f.write("dds: {transport: localhost}\nobstacle:\n  pipeline_file: %s\n"
                "  calibration: {frames: %d, output: %s, min_disparity_px: 9, "
                "max_disparity_px: 40}\n" % (pipeline, CALIBRATE_FRAMES, output))
    cal = run.spawn("calibrate_" + tag, [run.bin("services/obstacle/xhmap-obstacles"), "--config",
                                         config, "--domain", str(run.domain), "--calibrate",
                                         str(CALIBRATE_FRAMES)])
    status = cal.wait(60)
    run.check(status == 0, "%s: --calibrate %d finished with status 0" % (tag, CALIBRATE_FRAMES))
    text = open(output).read() if os.path.exists(output) else ""
    base = re.search(r"base_row_px: ([-\d.]+)", text)
    inc = re.search(r"increment_rows_per_px: ([-\d.]+)", text)
    run.check(base is not None and abs(float(base.group(1)) - scene.FLOOR_BASE_ROW_PX) < 1.0,
              "%s: calibrated base row %s is within 1 row of the exact %.2f"
              % (tag, base.group(1) if base else "?", scene.FLOOR_BASE_ROW_PX))
    run.check(inc is not None and
              abs(float(inc.group(1)) - scene.FLOOR_INCREMENT_ROWS_PER_PX) < 0.1,
              "%s: calibrated increment %s is within 0.1 of the exact %.3f rows/px"
              % (tag, inc.group(1) if inc else "?", scene.FLOOR_INCREMENT_ROWS_PER_PX))
    return cal.lines(), text


def calibrate_in(run, folder):
    root = os.path.abspath(os.path.join(run.config_dir, "..", ".."))
    empty_floor = os.path.join(root, "config", "scenes", "empty_floor.yaml")
    pipeline = os.path.join(root, "config", "pipeline.yaml")
    with open(os.path.join(folder, "camera.yaml"), "w") as f:
        f.write("dds: {transport: localhost}\ncamera:\n  rate_hz: 10.0\n  source:\n"
                "    type: scene\n    scene: {file: %s, mode: stereo_pair}\n" % empty_floor)
    with open(os.path.join(folder, "tilt.yaml"), "w") as f:
        f.write("dds: {transport: localhost}\ntilt:\n  rate_hz: 50\n  source: simulated\n"
                "  simulated:\n    roll: {offset_deg: %g, amplitude_deg: 0}\n"
                "    pitch: {offset_deg: %g, amplitude_deg: 0}\n    noise_deg: 0.05\n"
                "    seed: 5\n" % (CALIBRATE_TILT_ROLL_DEG, CALIBRATE_TILT_PITCH_DEG))
    run.start("camera", os.path.join(folder, "camera.yaml"))

    lines, text = calibrate(run, folder, pipeline, "level")
    said = [l for l in lines if l.startswith("tilt at calibration:")]
    run.check(len(said) == 1 and "assumed level" in said[0],
              "no tilt stream: it says the tilt is assumed level: %s" % (said or "?"))
    roll, pitch = recorded_tilt_deg(text)
    run.check(roll == 0.0 and pitch == 0.0,
              "and records roll %.3f deg, pitch %.3f deg" % (roll, pitch))

    # Started together: --calibrate waits for the tilt stream to be
    # discovered, and skips frames older than its first sample.
    run.start("tilt", os.path.join(folder, "tilt.yaml"))
    lines, text = calibrate(run, folder, pipeline, "imu")
    said = [l for l in lines if l.startswith("tilt at calibration:")]
    run.check(len(said) == 1 and "measured: mean IMU tilt of 10 of 10 frames" in said[0],
              "with the tilt service: it says the tilt is measured on all 10 frames: %s"
              % (said or "?"))
    roll, pitch = recorded_tilt_deg(text)
    run.check(abs(roll - CALIBRATE_TILT_ROLL_DEG) < 0.1 and
              abs(pitch - CALIBRATE_TILT_PITCH_DEG) < 0.1,
              "and records roll %.3f deg, pitch %.3f deg against the tilt service's %.3f, %.3f"
              % (roll, pitch, CALIBRATE_TILT_ROLL_DEG, CALIBRATE_TILT_PITCH_DEG))
