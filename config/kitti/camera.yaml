# Camera service for the KITTI stereo rig (grey cameras, rectified pairs of
# about 1241x376 px): f = 707.0912 px, B = 0.537 m, principal point
# (601.8873, 183.1104), mounted about 1.65 m above the road. Schema: see
# ../camera.yaml. xhmap-match uses the matcher below on any pair given to it
# (KITTI's frames differ by a few pixels in size); the camera service reads
# the pairs named under source.
dds:
  transport: default
  namespace: ""

frames: {base: base_link, camera: camera_link, optical: camera_left_optical_frame}
mounting: {height_m: 1.65, pitch_deg: 0, roll_deg: 0}
publish_left_image: false

camera:
  rate_hz: 10.0
  loop: false
  source:
    type: files
    files:
      left_files: kitti/*_10_left.png     # relative to this file
      right_files: kitti/*_10_right.png
  camera: {focal_px: 707.0912, baseline_m: 0.537, cx_px: 601.8873, cy_px: 183.1104,
           width: 1241, height: 376}
  # 128 levels reach 3 m (fB / 128); SGBM with small blocks keeps thin
  # obstacles (poles, pedestrians) and the road's texture.
  matcher:
    algorithm: sgbm
    num_disparities: 128
    block_size: 5
    uniqueness_ratio: 10
    speckle_window_size: 100
    speckle_range_px: 2
    disp12_max_diff_px: 1
    pre_filter_cap: 63
