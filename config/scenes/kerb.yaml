# The demo camera facing a 0.12 m kerb across the whole view at 3 m, the
# floor flat on either side, and a box on the raised side. The kerb's face
# is labelled floor (an obstacle of the ground, not an object). Schema: see
# demo.yaml.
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
  seed: 5
max_range_m: 12.0
ground:
  segments:
    - {start_x_m: 3.0, slope_deg: 0.0, step_m: 0.12}
boxes:
  - center_m: [4.5, 0.8]       # on the kerb's top: its base 0.12 m up
    size_m: [0.4, 0.4, 0.6]
