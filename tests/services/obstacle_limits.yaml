# Obstacle service for the hostile-input test: the shipped pipeline, and
# limits small enough that the memory bound is tight (the scene's frames
# are 640 x 480).
dds:
  transport: localhost
obstacle:
  frame_id: base_link
  tilt_timeout_s: 0.5
  pipeline_file: ../../config/pipeline.yaml
  limits:
    max_frame_width_px: 1024
    max_frame_height_px: 1024
    max_queued_frames: 2
    max_stamp_ahead_s: 5.0
    max_resident_mb: 96
