# XH-map obstacle pipeline for the KITTI stereo rig (config/kitti/camera.yaml):
# 1241x376 px, f = 707.0912 px, B = 0.537 m (fB = 379.7 px m), camera 1.65 m
# above the road and level. The grid reaches 22 m ahead.
camera:
  height_m: 1.65

# 80 bands of about 15.5 columns (0.44 m wide at 20 m); bins of 0.5 px
# centred on 16..127 px, 23.7 m .. 3.0 m.
xh_map:
  band_count: 80
  min_disparity_px: 16.0
  max_disparity_px: 127.0
  bin_width_px: 0.5

roll_compensation:
  enabled: true
  deadband_rad: 0.0

# The floor's residual roll (see config/pipeline.yaml). Off here: it was
# measured on the demo camera's calibrated floor, not on KITTI's online road
# band, and KITTI frames come with no IMU roll to correct.
floor_roll:
  enabled: false
  column_step: 16            # sample every 16th column ... [px]
  row_step: 8                # ... of every 8th row [px]
  window_rows: 40            # floor candidates: this far from the floor line [rows]
  min_inliers: 150           # fewer floor samples: the IMU's roll alone
  max_rms_rows: 4.0          # a fit spread wider than this: the IMU's roll alone [rows]
  max_residual_rad: 0.1745   # larger residuals (10 deg) are refused [rad]

# The road is fitted in each frame's v-disparity (increment about h / B =
# 3.1 rows per px).
floor:
  mode: online
  pitch_compensation: false
  online:
    min_disparity_px: 16.0
    max_disparity_px: 110.0
    level_width_px: 1.0
    column_step: 2
    min_level_pixels: 20
    inlier_threshold_rows: 3.0
    spread_rows: 6.0

# Cars, pedestrians, poles and walls between 0.3 m (above kerbs) and 2 m.
height_band:
  top_fraction: 0.0
  metric: true
  min_height_m: 0.30
  max_height_m: 2.00

# A 0.4 m cell at 5 m holds 12 bins: a verge or kerb receding along the
# road leaves each below the thresholds, so cells that are no obstacle on
# their own pool their pixels per grid cell; 0.002 m^2 is about 4.5 x 4.5 cm.
evidence:
  occupied_min_count: 25
  occupied_min_area_m2: 0.002
  pool_in_grid_cells: true
  saturation_area_m2: 0.2
  free_min_floor_pixels: 10
  cell_values: trinary

# 0.4 m cells: 0..22 m ahead, 10 m to each side.
grid:
  resolution_m: 0.4
  width_cells: 55
  height_cells: 50
  origin_x_m: 0.0
  origin_y_m: -10.0

extraction:
  min_detection_pixels: 60
  eight_connected: true
