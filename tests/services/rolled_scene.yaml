# tests/services/static_scene.yaml with the camera rolled 4 degrees (left
# side up), for the tilt-kill scenario: the grid is only right when the
# roll is compensated. Obstacles as in static_scene.yaml (schema: see
# config/scenes/demo.yaml).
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
  roll_deg: 4.0
noise:
  disparity_sigma_px: 0.15
  dropout_fraction: 0.02
  image_sigma: 2.0
  seed: 1
max_range_m: 12.0
boxes:
  - center_m: [2.2, 0.5]       # static crate, slightly turned
    size_m: [0.4, 0.4, 0.5]
    yaw_deg: 20.0
  - center_m: [3.2, -1.5]      # standing
    size_m: [0.3, 0.5, 1.2]
cylinders:
  - center_m: [4.5, -0.3]      # static bin
    radius_m: 0.2
    height_m: 0.8
  - center_m: [5.8, 2.0]       # standing on the left
    radius_m: 0.25
    height_m: 1.0
