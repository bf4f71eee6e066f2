# The paper's XH-map (section 4.2) on the demo camera: 640x480, f = 486 px,
# B = 0.12 m, principal point (319.5, 239.5), 0.6 m above the floor,
# pitched 0.1 rad nose down (f B = 58.32 px m).
#
# The paper keeps disparity levels 4..24 of its Bumblebee, "about 1 m to
# 5.3 m", histogrammed into 20 bands of 32 columns over a 0..32 range. Its
# levels are that camera's scaled disparity, not ours, so the preset keeps
# what they mean: the same depth window and the same number of levels. On
# the demo camera Z = 5.3 m is d = 58.32 / 5.3 = 11.0 px and Z = 1 m is
# d = 58.3 px; 21 levels (4..24) from 11 to 58 px are 2.35 px apart, the
# nearest (d = 58) at 1.006 m, the farthest (d = 11) at 5.30 m. The paper's
# 0..32 range only holds those 21 levels; the bins outside them were never
# read, so the preset does not make them.
camera:
  height_m: 0.6              # optical centre above the floor [m]

xh_map:
  band_count: 20             # 32 columns each
  min_disparity_px: 11.0     # level 4: 5.30 m
  max_disparity_px: 58.0     # level 24: 1.006 m
  bin_width_px: 2.35         # 21 levels

roll_compensation:
  enabled: true
  deadband_rad: 0.0          # below this no rotation [rad]

# The floor measures the roll the IMU gets wrong (a late or lagging IMU
# leaves the floor rotated by the compensation): a plane fitted to sparse
# floor pixels of the frame as it is about to be compensated gives the
# residual roll, added to the IMU's; without a usable floor the IMU's roll
# alone. On: with the IMU 50 ms late on a +-5 deg 2 Hz roll it takes the
# worst frame's false obstacle cells from 527 to 0 (tests/scene/
# roll_lag_scene_test.cpp), changes nothing with the IMU on time, and costs
# about 60 us per 640x480 frame (benchmarks/xh/floor_roll_benchmark.cpp).
floor_roll:
  enabled: true
  column_step: 16            # sample every 16th column ... [px]
  row_step: 8                # ... of every 8th row [px]
  window_rows: 40            # floor candidates: this far from the floor line [rows]
  min_inliers: 150           # fewer floor samples: the IMU's roll alone
  max_rms_rows: 4.0          # a fit spread wider than this: the IMU's roll alone [rows]
  max_residual_rad: 0.1745   # larger residuals (10 deg) are refused [rad]

# The paper's floor cancellation: a band calibrated on an empty floor,
# its base moved with the pitch from the tilt sensor. The demo camera's
# file holds the exact flat-floor line, valid at every disparity; fitted
# again (xhmap-obstacles --calibrate --config config/paper/obstacle.yaml)
# it is fitted over the paper's levels, 11..58 px.
floor:
  mode: calibrated
  calibration_file: ../floor_calibration.yaml   # relative to this file
  pitch_compensation: true
  online:                    # not used in calibrated mode
    min_disparity_px: 11.0
    max_disparity_px: 58.0
    column_step: 2
    spread_rows: 6.0

# The paper drops the top third of the image and nothing else.
height_band:
  top_fraction: 0.3333
  metric: false
  min_height_m: 0.10         # not used with metric false
  max_height_m: 2.00

# The paper has no occupancy threshold: every cell with a count q > 0 is
# drawn, as a disc of diameter q c (the disc map). The grid comes as close
# as the evidence options allow: one pixel makes an obstacle cell, with no
# area rule, and every cell seen in front of the nearest obstacle is free
# (no floor pixels needed). What differs: the grid still marks cells outside
# the view and behind obstacles unknown, and an obstacle cell is 100
# whatever q is (the disc map carries q).
evidence:
  occupied_min_count: 1
  occupied_min_area_m2: 0.0
  saturation_area_m2: 0.05
  free_min_floor_pixels: 0
  cell_values: trinary

# Occupancy grid in base_link (x forward, y left): 6 m x 8 m at 0.1 m.
grid:
  resolution_m: 0.1
  width_cells: 60            # along x
  height_cells: 80           # along y
  origin_x_m: 0.0
  origin_y_m: -4.0

extraction:
  min_detection_pixels: 60
  eight_connected: true
