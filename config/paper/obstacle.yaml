# Obstacle service of the paper preset (README, "The paper's system"): the
# paper's XH-map (pipeline.yaml here), its grey-level obstacle map published
# on rt/obstacles/disc_map, and its 2-state [Z, X] UKF per obstacle. The
# schema is in ../obstacle.yaml. Relative paths are taken from this file's
# folder.

dds:
  transport: default     # default | localhost | udp | discovery_client
  namespace: ""
  security:
    enclave: /xhmap/obstacles
    keystore: ""

obstacle:
  frame_id: base_link
  cx_px: -1                # principal point [px]; -1: the image centre
  cy_px: -1
  tilt_timeout_s: 0.5      # an IMU sample older than this is stale [s]
  tilt_latency_s: 0.0      # how late the IMU angles are on their stamps: with a roll
                           # rate the roll is carried to the frame time and this much on [s]
  publish_xhmap: true
  publish_tracks: true
  publish_disc_map: true
  pipeline_file: pipeline.yaml

  # The paper's picture: D = q c, with c chosen for a good appearance. The
  # demo's crate 2 m away puts 1000 to 3000 pixels in a cell of the XH-map
  # (a disc of 10 to 30 px, 0.2 to 0.6 m), a speckle a few (no disc).
  disc_map:
    scale_px_per_count: 0.01 # c [px per pixel]
    max_diameter_px: 40      # D is clamped to this [px]
    resolution_m: 0.02       # [m] per picture pixel: 300 x 300 px
    width_m: 6.0             # across [m]
    depth_m: 6.0             # ahead [m]

  # The paper's filter: a static obstacle, state [Z, X], measurement
  # (d, u). Its experiment knows the obstacle stands still (no process
  # noise); a small random walk lets a track follow an obstacle that moves
  # slowly (the demo scene has two at 0.1 m/s).
  tracking:
    motion_model: constant_position
    position_noise_std_m: 0.05   # [m / sqrt(s)]
    disparity_std_px: 0.5
    column_std_px: 2.0
    gate_chi2: 9.21          # 99% in (d, u)
    confirm_hits: 3
    confirm_window: 5
    max_misses: 5
    max_coasting_misses: 50
    min_pixel_fraction: 0.25
    reset_after_time_jump_s: 1.0

  limits:
    max_frame_width_px: 4096
    max_frame_height_px: 4096
    max_queued_frames: 2
    max_queued_imu_samples: 50
    max_writers: 16
    max_stamp_ahead_s: 5.0
    max_resident_mb: 512

  # --calibrate with this file fits the floor band over the paper's levels
  # and writes the file pipeline.yaml reads.
  calibration:
    frames: 30
    output: ../floor_calibration.yaml
    min_disparity_px: 11
    max_disparity_px: 58
