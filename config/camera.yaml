# Camera service demo: the synthetic scene scenes/demo.yaml rendered to a
# textured stereo pair and matched with StereoBM at 15 Hz. Needs no hardware.
# xhmap-camera publishes 32FC1 stereo_msgs/DisparityImage on rt/stereo/disparity
# (QoS sensor_data), the rectified left image as sensor_msgs/Image (mono8) on
# rt/stereo/left/image_rect when publish_left_image is true, and its status on
# rt/diagnostics once a second.
#
# Top level (unknown keys are errors):
#   dds:                 transport: default | localhost | udp | discovery_client;
#                        namespace (inserted after rt/); profiles_file; domain_id
#                        (-1 = ROS_DOMAIN_ID)
#   frames:              frame ids (REP-103): base (default base_link, the
#                        obstacle service's grid frame), camera (default
#                        camera_link), optical (default camera_left_optical_frame,
#                        header.frame_id of every message); letters, digits,
#                        '_' and '/', no leading '/'
#   mounting:            how the left camera sits on base: height_m [m] above
#                        the base origin on the floor, pitch_deg | pitch_rad
#                        (positive: nose down), roll_deg | roll_rad (positive:
#                        left side up); not with a scene source (its own
#                        mounting is used). Published once as base -> camera ->
#                        optical on rt/tf_static (reliable, transient local, as
#                        ROS 2's static broadcaster); without it, nothing is.
#   publish_left_image   also publish the rectified left image (default false)
#   camera:              the camera core, schema below
#
# camera: (read by xhmap::stereo::CreateCameraOptions; relative paths are
# taken from this file's folder)
#   rate_hz        [Hz] frame rate, also the time step of files and scenes (default 15)
#   loop           finite sources start again at their end (default true)
#   source:
#     type         scene | files | video | replay | mcap; the section of that name
#                  follows, and only that one
#     scene:       file (a scene file) or scene (an inline scene mapping);
#                  mode: stereo_pair (render and match, default) | ground_truth
#                  (the exact disparity, no matching); num_frames (0 = endless);
#                  start_time_s
#     files:       left_pattern + right_pattern (printf-style, "left_%06d.png")
#                  with start_index, or left_files + right_files (a path or a
#                  glob each, sorted by name); 8-bit grey or colour PNG, JPEG,
#                  BMP, PGM/PPM or PFM images (other formats are refused: their
#                  size cannot be checked before decoding);
#                  max_image_width, max_image_height [px] 1..16384 (default
#                  8192 each): a file whose header declares more is refused
#                  before it is decoded
#     video:       layout: two_devices (left_device, right_device) |
#                  side_by_side (device; left half = left camera); a device is
#                  an index (0) or a path/URL; width, height [px], fps: what
#                  to ask of the device (0 = its default)
#     replay:      pattern + start_index, or files (a path or a glob);
#                  format: auto | plain8 | plain16 | kitti | pfm; scale16
#                  [px per count] for plain16; max_image_width,
#                  max_image_height as for files
#     mcap:        a recording (xhmap-record or rosbag2 MCAP) played back as
#                  recorded, same bytes and header stamps: path (required),
#                  topic (/stereo/disparity), rate (1 = recorded speed, 2 =
#                  twice as fast, 0 = no waiting), loop (false), step (false:
#                  true = one frame per line on standard input); rate_hz,
#                  loop above, camera, calibration and matcher do not apply
#                  (README, "Replay")
#   camera:        {focal_px, baseline_m, cx_px, cy_px, width, height}: the
#                  rectified geometry of files, video or replay input (not
#                  with scene, which brings its own, nor with calibration);
#                  in this file that is camera.camera
#   calibration:   raw files or video to rectify: {format: opencv, file} (an
#                  OpenCV stereo YAML with K1 D1 R1 P1 K2 D2 R2 P2) or
#                  {format: ros, left, right} (two camera_info YAML files)
#   matcher:       (not with replay or ground truth) every key optional:
#     algorithm           bm (cv::StereoBM, default) | sgbm (cv::StereoSGBM)
#     min_disparity       [px] >= 0
#     num_disparities     [px] search range, a multiple of 16 (default 64)
#     block_size          [px] odd; bm 5..255 (default 15), sgbm 1..255 (default 5)
#     uniqueness_ratio    [%] 0..100 (default 15)
#     speckle_window_size [px] largest speckle removed, 0 disables (default 100)
#     speckle_range_px    [px] disparity step between blobs (default 2)
#     disp12_max_diff_px  [px] left-right check, -1 disables (default 1)
#     pre_filter_cap      bm 1..63 (default 31), sgbm (default 63)
#     crop_to_valid_window  zero the border where the search is cut (default true)
#     bm only:   pre_filter_type xsobel | normalized_response, pre_filter_size
#                (odd 5..255, default 9), texture_threshold (default 10)
#     sgbm only: p1, p2 (0 = 8 and 32 * block_size^2), sgbm_mode
#                sgbm | hh | sgbm_3way | hh4
# Output: CV_32FC1 disparities [px] (OpenCV's 1/16 px fixed point divided by
# 16), max disparity = min_disparity + num_disparities - 1, delta_d = 1/16,
# and the valid window. min disparity is the smallest match reported,
# min_disparity or 1/16 when that is 0; no match is written as 0, below it
# (stereo_msgs/DisparityImage: any value below min_disparity is invalid).
# Ready disparities (replay, ground truth) state min = the source's step, or
# the frame's smallest positive value when lower.

dds:
  transport: default     # default | localhost | udp | discovery_client
  namespace: ""
  # DDS Security, on with ROS_SECURITY_ENABLE=true (README, Secure deployment):
  # this service's enclave, and the keystore used when ROS_SECURITY_KEYSTORE
  # is empty.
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
      file: scenes/demo.yaml
      mode: stereo_pair
      num_frames: 0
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
