# Camera service on recorded image pairs: raw left/right PNG files named
# left_000000.png, right_000000.png, ... in a folder "pairs" beside this file,
# rectified with the example calibration and matched with StereoBM, replayed
# at 15 Hz and looped. Schema: see camera.yaml.
#
# For already rectified pairs drop 'calibration' and give the geometry
# (inside the camera: section):
#   camera: {focal_px: 486.0, baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5,
#            width: 640, height: 480}
# For a sorted set of files instead of a numbered sequence:
#   left_files: pairs/left_*.png
#   right_files: pairs/right_*.png

dds:
  transport: default     # default | localhost | udp | discovery_client
  namespace: ""

frames: {base: base_link, camera: camera_link, optical: camera_left_optical_frame}
# How the left camera sits on base_link, for the transforms on rt/tf_static
# (without it none are sent).
mounting: {height_m: 0.6, pitch_deg: 5.7296, roll_deg: 0}
publish_left_image: false

camera:
  rate_hz: 15.0
  loop: true
  source:
    type: files
    files:
      left_pattern: pairs/left_%06d.png
      right_pattern: pairs/right_%06d.png
      start_index: 0
  calibration:
    format: opencv
    file: calibration/stereo_example.yaml
  matcher:
    algorithm: bm
    num_disparities: 64
    block_size: 15
