# Camera service for the service tests: the static scene, rendered and
# matched with StereoBM at 10 Hz.
dds:
  transport: localhost
frames: {base: base_link, camera: camera_link, optical: camera_left_optical_frame}
publish_left_image: false
camera:
  rate_hz: 10.0
  loop: true
  source:
    type: scene
    scene:
      file: static_scene.yaml
      mode: stereo_pair
      num_frames: 0
  matcher:
    algorithm: bm
    num_disparities: 64
    block_size: 15
