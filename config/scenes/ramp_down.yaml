# The demo camera over a floor that falls 5 degrees from 3 m on, with a bin
# on the slope. Schema: see demo.yaml.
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
  seed: 4
max_range_m: 12.0
ground:
  segments:
    - {start_x_m: 3.0, slope_deg: -5.0, step_m: 0.0}
cylinders:
  - center_m: [4.5, -0.5]      # on the slope: its base 0.131 m down
    radius_m: 0.25
    height_m: 0.8
