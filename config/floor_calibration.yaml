# Floor band of the XH-map obstacle pipeline for the demo camera (640x480,
# f = 486 px, B = 0.12 m, 0.6 m up, pitch 0.1 rad): the exact flat-floor
# line v_floor(d) = cy - f tan(pitch) + d h / (B cos(pitch)) at d = 9 px,
# with a spread for matcher noise. xhmap-calibrate writes files like this.
floor_band:
  reference_disparity_px: 9
  base_row_px: 235.9632907
  increment_rows_per_px: 5.025104592
  spread_rows: 6
tilt:
  roll_rad: 0
  pitch_rad: 0.1
camera:
  focal_px: 486
  baseline_m: 0.12
  cx_px: 319.5
  cy_px: 239.5
  width: 640
  height: 480
