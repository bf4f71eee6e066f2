# Obstacle service for the service tests: the shipped pipeline.
dds:
  transport: localhost
obstacle:
  frame_id: base_link
  tilt_timeout_s: 0.5
  pipeline_file: ../../config/pipeline.yaml
