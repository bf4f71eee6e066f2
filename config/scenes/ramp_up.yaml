# The demo camera over a floor that rises 5 degrees from 3 m on, with a box
# standing on the ramp and a bin on the flat part before it: a slope the
# robot can climb, not an obstacle. Schema: see demo.yaml.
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
noise:
  disparity_sigma_px: 0.15
  dropout_fraction: 0.02
  image_sigma: 2.0
  seed: 3
max_range_m: 12.0
ground:
  segments:
    - {start_x_m: 3.0, slope_deg: 5.0, step_m: 0.0}
boxes:
  - center_m: [4.2, 0.4]       # on the ramp: its base 0.105 m up
    size_m: [0.4, 0.4, 0.5]
    yaw_deg: 15.0
cylinders:
  - center_m: [2.0, -0.8]      # on the flat floor
    radius_m: 0.2
    height_m: 0.8
