# The demo camera over a floor that ends at 6 m (a drop-off): beyond it the
# camera sees nothing (no match). A box stands before the edge. Schema: see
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
  seed: 6
max_range_m: 12.0
ground:
  end_x_m: 6.0
boxes:
  - center_m: [3.0, -0.8]
    size_m: [0.4, 0.4, 0.5]
