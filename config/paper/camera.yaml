# Camera service of the paper preset: the demo scene (../scenes/demo.yaml)
# rendered to a stereo pair and matched with StereoBM at 15 Hz, as the
# default demo does; the paper's camera delivered disparity at about 12 to
# 15 frames per second. The schema is in ../camera.yaml. Relative paths are
# taken from this file's folder.
dds:
  transport: default     # default | localhost | udp | discovery_client
  namespace: ""
  security:
    enclave: /xhmap/camera
    keystore: ""
frames: {base: base_link, camera: camera_link, optical: camera_left_optical_frame}
publish_left_image: false
camera:
  rate_hz: 15.0
  loop: true
  source:
    type: scene
    scene:
      file: ../scenes/demo.yaml
      mode: stereo_pair
      num_frames: 0
  # 64 levels reach d = 63 px (0.93 m), beyond the paper's nearest, 58 px.
  matcher:
    algorithm: bm
    min_disparity: 0
    num_disparities: 64
    block_size: 15
    uniqueness_ratio: 15
    speckle_window_size: 100
    speckle_range_px: 2
    disp12_max_diff_px: 1
    pre_filter_type: xsobel
    pre_filter_size: 9
    pre_filter_cap: 31
    texture_threshold: 10
