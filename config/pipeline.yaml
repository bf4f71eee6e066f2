# XH-map obstacle pipeline for the demo camera: 640x480, f = 486 px,
# B = 0.12 m, principal point (319.5, 239.5), 0.6 m above the floor,
# pitched 0.1 rad nose down. f and B come with every disparity frame; the
# values here only set the ranges below (Z = f B / d = 58.32 / d m).
camera:
  height_m: 0.6              # optical centre above the floor [m]

# Column bands x disparity bins. Bins are centred on disparity levels:
# 9..40 px is 6.5 m .. 1.46 m, covering obstacles from 1.5 m to 6 m.
xh_map:
  band_count: 20             # 32 columns each
  min_disparity_px: 9.0
  max_disparity_px: 40.0
  bin_width_px: 1.0

# Rotate by (measured - calibrated) roll about the principal point.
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

# profile: the calibrated band seeds a ground profile fitted to every frame,
# so ramps up to slope_limit_deg are floor and steeper ground, kerbs, walls
# and drop-offs are not; its band follows the disparity noise measured on
# the floor. calibrated: the band alone, moved with the pitch (a flat floor).
floor:
  mode: profile              # profile | calibrated | online | none
  calibration_file: floor_calibration.yaml   # relative to this file
  pitch_compensation: true   # move the band with the measured pitch
  profile:                   # used in 'profile' mode
    slope_limit_deg: 10.0    # steeper ground is an obstacle
    knot_spacing_m: 0.5      # depth between the profile's knots
    noise_sigmas: 3.0        # band half-width in disparity noise stds
    min_spread_px: 0.5       # least band half-width
  online:                    # used in 'online' mode
    min_disparity_px: 9.0
    max_disparity_px: 40.0
    column_step: 2
    spread_rows: 6.0

# The paper removes the top third of the image; the metric band keeps
# points between these heights above the floor.
height_band:
  top_fraction: 0.3333
  metric: true
  min_height_m: 0.10
  max_height_m: 2.00

# XH-map counts as evidence: a cell is an obstacle when it has this many
# pixels and they cover this much area, count * (B / d)^2, which does not
# depend on the distance.
evidence:
  occupied_min_count: 25       # pixels
  occupied_min_area_m2: 0.004  # about 6 cm x 6 cm
  saturation_area_m2: 0.05     # occupancy 100 from this area
  free_min_floor_pixels: 10    # floor pixels a cell needs to be free
  # Profile mode: disparity noise spreads a surface over its neighbouring
  # bins; within this many noise stds, cells below the ratio of the largest
  # give it their pixels (0: off).
  depth_fold_sigmas: 2.0
  depth_fold_ratio: 0.65
  # Sum the pixels of cells too small on their own per grid cell, for grids
  # whose near cells span many bins (config/kitti/pipeline.yaml).
  pool_in_grid_cells: false
  # What an obstacle cell holds: trinary writes 100, which Nav2's static
  # layer with its defaults (lethal_cost_threshold 100, trinary_costmap
  # true) reads as lethal; graded writes 65..100 by the area, for
  # consumers that read a probability (Nav2 would take 65..99 as free).
  cell_values: trinary

# Occupancy grid in base_link (x forward, y left): 8 m x 8 m at 0.1 m.
grid:
  resolution_m: 0.1
  width_cells: 80            # along x
  height_cells: 80           # along y
  origin_x_m: 0.0
  origin_y_m: -4.0

extraction:
  min_detection_pixels: 60
  eight_connected: true
