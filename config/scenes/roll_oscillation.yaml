# The demo scene seen by a camera whose roll swings +-5 degrees at 2 Hz
# about its mounting's (a robot rocking), to exercise tracking of a roll
# that changes from frame to frame. Schema: see demo.yaml.
camera:
  focal_px: 486.0
  baseline_m: 0.12
  cx_px: 319.5
  cy_px: 239.5
  width: 640
  height: 480
mounting:
  height_m: 0.6
  pitch_rad: 0.1
  roll_rad: 0.0
  roll_motion: {amplitude_deg: 5.0, frequency_hz: 2.0, phase_deg: 0.0}
noise:
  disparity_sigma_px: 0.15
  dropout_fraction: 0.02
  image_sigma: 2.0
  seed: 7
max_range_m: 12.0
boxes:
  - center_m: [2.2, 0.5]
    size_m: [0.4, 0.4, 0.5]
    yaw_deg: 20.0
  - center_m: [3.2, -1.5]
    size_m: [0.3, 0.5, 1.2]
    velocity_mps: [0.0, 0.1]
cylinders:
  - center_m: [4.5, -0.3]
    radius_m: 0.2
    height_m: 0.8
  - center_m: [5.8, 2.0]
    radius_m: 0.25
    height_m: 1.0
    velocity_mps: [-0.1, 0.0]
