# Camera service for the soak run (benchmarks/services/soak.sh): the static
# scene's exact disparity (no rendering of images, no matching) at 30 Hz, so
# the three services keep up on two cores for as long as the run lasts.
dds:
  transport: localhost
frames: {base: base_link, camera: camera_link, optical: camera_left_optical_frame}
publish_left_image: false
camera:
  rate_hz: 30.0
  loop: true
  source:
    type: scene
    scene:
      file: static_scene.yaml
      mode: ground_truth
      num_frames: 0
