# xhmap-evaluate for the KITTI stereo rig: the grid of config/kitti/pipeline.yaml
# scored against the LiDAR ground-truth disparity (docs/evaluation.md).

# The rectified left camera of the pairs and their LiDAR disparity (as in
# camera.yaml); the pipeline gets this pitch (nose down positive).
camera: {focal_px: 707.0912, baseline_m: 0.537, cx_px: 601.8873, cy_px: 183.1104, pitch_rad: 0.0}

# A grid cell is an obstacle of the reference when at least min_points LiDAR
# points stand between the pipeline's height band limits above the road
# plane. Cells match within tolerance_cells (0: the same cell). Scores are
# given for each range bin [edge, next edge) along x [m].
reference:
  min_points: 3
  tolerance_cells: 1
  range_edges_m: [0, 10, 20]

# Each grid is made with the floor calibrated from its own disparity (one
# frame: FloorCalibrator; the pipeline's floor when no floor line is found):
# the band, the pitch from its horizon, the camera height from its increment.
floor:
  from_frame: true
  min_disparity_px: 16.0
  max_disparity_px: 100.0
  level_width_px: 1.0
  min_level_pixels: 30
  inlier_threshold_rows: 3.0
  spread_quantile: 0.95
  max_spread_rows: 20.0
  estimate_roll: true

# RANSAC road plane from the LiDAR points nearer than max_depth_m.
plane:
  inlier_distance_m: 0.10
  max_depth_m: 30.0
  iterations: 300
  seed: 1
