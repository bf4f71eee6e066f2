# A cluttered floor: ten obstacles of mixed sizes between 1.5 and 8 m, some
# close together, some partly hidden behind others, three moving; stronger
# noise than the demo. Schema: see demo.yaml.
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
  disparity_sigma_px: 0.3
  dropout_fraction: 0.05
  image_sigma: 4.0
  seed: 4
max_range_m: 12.0
boxes:
  - center_m: [1.6, 0.5]
    size_m: [0.3, 0.3, 0.25]   # low step, below the top-third cut
  - center_m: [2.2, -0.7]
    size_m: [0.5, 0.8, 0.9]
    yaw_deg: -30.0
  - center_m: [3.0, 0.1]
    size_m: [0.2, 0.2, 1.5]    # thin post
  - center_m: [4.0, 1.2]
    size_m: [1.2, 0.4, 0.7]
    yaw_deg: 45.0
    velocity_mps: [0.0, -0.15]
  - center_m: [6.5, -1.0]
    size_m: [2.0, 0.5, 1.0]    # wall segment, partly behind the nearer box
  - center_m: [7.5, 2.0]
    size_m: [0.6, 0.6, 0.6]
    velocity_mps: [-0.2, 0.0]
cylinders:
  - center_m: [2.6, 1.1]
    radius_m: 0.1
    height_m: 0.6
  - center_m: [3.4, -0.3]
    radius_m: 0.15
    height_m: 0.4
  - center_m: [5.0, 0.4]
    radius_m: 0.3
    height_m: 1.1
  - center_m: [5.5, -2.0]
    radius_m: 0.2
    height_m: 0.9
    velocity_mps: [0.0, 0.12]
