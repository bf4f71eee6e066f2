# Obstacle service: XH-map pipeline and UKF tracker on the disparity of
# rt/stereo/disparity, tilt from rt/tilt/imu. Relative paths are taken from
# this file's folder.

dds:
  transport: default     # default | localhost | udp | discovery_client
  namespace: ""          # inserted after rt/ in every topic name
  # DDS Security, on with ROS_SECURITY_ENABLE=true (README, Secure deployment):
  # this service's enclave, and the keystore used when ROS_SECURITY_KEYSTORE
  # is empty.
  security:
    enclave: /xhmap/obstacles
    keystore: ""

obstacle:
  frame_id: base_link      # frame of the grid and the tracks (REP-103)
  cx_px: -1                # principal point [px]; -1: the image centre
  cy_px: -1
  tilt_timeout_s: 0.5      # an IMU sample older than this is stale [s]
  tilt_latency_s: 0.0      # how late the IMU angles are on their stamps: with a roll
                           # rate the roll is carried to the frame time and this much on [s]
  publish_xhmap: true
  publish_tracks: true
  publish_disc_map: false  # the paper's grey-level map on rt/obstacles/disc_map (mono8)
  pipeline_file: pipeline.yaml   # XH-map stages, floor band, grid (see that file)

  # The disc map: one disc of diameter D = q c per XH-map cell with q > 0
  # pixels, seen from above, camera at the bottom centre.
  disc_map:
    scale_px_per_count: 0.5  # c [px per pixel]
    max_diameter_px: 40      # D is clamped to this [px]
    resolution_m: 0.02       # [m] per picture pixel
    width_m: 8.0             # across [m]
    depth_m: 6.0             # ahead [m]

  # One UKF per obstacle (see services/obstacle/tracking).
  tracking:
    # constant_velocity: state [X, Z, vX, vZ], white-noise acceleration
    # (acceleration_std_mps2); constant_position: the paper's [Z, X] of a
    # static obstacle, a random walk of position_noise_std_m per sqrt(s).
    motion_model: constant_velocity
    position_noise_std_m: 0.05   # constant_position only [m / sqrt(s)]
    disparity_std_px: 0.5
    column_std_px: 2.0
    acceleration_std_mps2: 1.0
    coasting_acceleration_std_mps2: 0.1   # the same while a track coasts unseen
    gate_chi2: 9.21          # 99% in (d, u)
    confirm_hits: 3          # M hits ...
    confirm_window: 5        # ... in N frames confirm a track
    max_misses: 5            # K misses delete it
    max_coasting_misses: 50  # ... or this many while a detection covers it (occluded, merged)
    min_pixel_fraction: 0.25 # a confirmed track takes no detection of fewer of its pixels
    reset_after_time_jump_s: 1.0   # a frame this far back in time restarts tracking [s]

  # What a remote peer can make the service hold or believe. A frame above
  # the size is dropped before it is deserialized (bad_disparity_oversized);
  # once samples are taken the service holds at most (max_queued_frames + 2)
  # frames of 4 x width x height bytes, whatever peers send (README: "Bad
  # input, hostile peers and limits").
  limits:
    max_frame_width_px: 4096
    max_frame_height_px: 4096
    max_queued_frames: 2     # disparity samples held before they are taken
    max_queued_imu_samples: 50   # IMU samples held before they are taken (1 s at 50 Hz)
    max_writers: 16          # remote writers per topic
    max_stamp_ahead_s: 5.0   # samples stamped further ahead of this clock are refused [s]
    max_resident_mb: 512     # above it the readers are made again, freeing what peers left [MB]

  # xhmap-obstacles --calibrate: frames of an empty floor, and where the
  # fitted band goes (point pipeline.yaml's floor.calibration_file at it).
  calibration:
    frames: 30
    output: floor_calibration.yaml
    min_disparity_px: 9
    max_disparity_px: 40
