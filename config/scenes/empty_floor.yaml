# The demo camera over an empty floor, for floor calibration and for checking
# that nothing is detected. Schema: see demo.yaml.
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
  seed: 1
max_range_m: 12.0
