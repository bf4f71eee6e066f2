# Obstacle service: XH-map pipeline and UKF tracker on the disparity of
# rt/stereo/disparity, tilt from rt/tilt/imu. Relative paths are taken from
# this file's folder.

dds:
  transport: localhost   # default | localhost | udp | discovery_client
  namespace: ""          # inserted after rt/ in every topic name

obstacle:
  frame_id: base_link      # frame of the grid and the tracks (REP-103)
  cx_px: -1                # principal point [px]; -1: the image centre
  cy_px: -1
  tilt_timeout_s: 0.5      # an IMU sample older than this is stale [s]
  publish_xhmap: true
  publish_tracks: true
  pipeline_file: pipeline.yaml   # XH-map stages, floor band, grid (see that file)

  # One constant-velocity UKF per obstacle (see services/obstacle/tracking).
  tracking:
    disparity_std_px: 0.5
    column_std_px: 2.0
    acceleration_std_mps2: 1.0
    gate_chi2: 9.21          # 99% in (d, u)
    confirm_hits: 3          # M hits ...
    confirm_window: 5        # ... in N frames confirm a track
    max_misses: 5            # K misses delete it

  # xhmap-obstacles --calibrate: frames of an empty floor, and where the
  # fitted band goes (point pipeline.yaml's floor.calibration_file at it).
  calibration:
    frames: 30
    output: floor_calibration.yaml
    min_disparity_px: 9
    max_disparity_px: 40
