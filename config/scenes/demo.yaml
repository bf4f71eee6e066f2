# Default scene of the demo: a 640x480 stereo camera 0.6 m above a flat floor,
# pitched 0.1 rad nose-down, looking at four obstacles between 1.5 and 6 m;
# two of them move slowly and stay apart.
#
# Scene file schema (read by xhmap::scene::LoadSceneFile; unknown keys are
# errors). Positions are in base_link (REP-103: x forward, y left, z up) with
# the origin below the camera at the height of the flat floor (z = 0);
# obstacles stand on the floor under their centre and move as
# position(t) = center_m + velocity_mps * t. An angle '<name>' is given as
# <name>_rad or <name>_deg, never both.
#   camera:       focal_px [px], baseline_m [m], cx_px, cy_px [px],
#                 width, height [px]                               (all required)
#   mounting:     height_m [m] (required); pitch_rad or pitch_deg (positive:
#                 nose down), roll_rad or roll_deg (positive: left side up),
#                 each optional, default 0
#     roll_motion: (optional) {amplitude_deg [0, 30), frequency_hz [0, 50]
#                 (both required), phase_deg (default 0)}: the roll at time t
#                 is roll + amplitude sin(2 pi frequency t + phase)
#   ground:       (optional, default the flat floor z = 0)
#     segments:   list sorted by start_x_m of {start_x_m [m] (required),
#                 slope_deg (-80, 80) (rise along +x, negative: down),
#                 step_m [m] (height change at start_x_m: a kerb up > 0, a
#                 step down < 0; its vertical face renders as floor)};
#                 before the first segment the floor is flat at z = 0
#     cross_slope_deg: (-45, 45), z grows by y tan(cross slope)
#     end_x_m:    [m] the floor ends here (a drop-off), nothing beyond
#   noise:        (optional) disparity_sigma_px [px], dropout_fraction [0..1],
#                 image_sigma [grey levels], seed (integer >= 0)
#   max_range_m:  (optional, default 20) deeper surfaces render as no match
#   boxes:        (optional) list of {center_m: [x, y], size_m: [sx, sy, sz],
#                 yaw_rad or yaw_deg (optional), velocity_mps: [vx, vy] (optional)}
#   cylinders:    (optional) list of {center_m: [x, y], radius_m, height_m,
#                 velocity_mps: [vx, vy] (optional)}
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
  disparity_sigma_px: 0.15
  dropout_fraction: 0.02
  image_sigma: 2.0
  seed: 1
max_range_m: 12.0
boxes:
  - center_m: [2.2, 0.5]       # static crate, slightly turned
    size_m: [0.4, 0.4, 0.5]
    yaw_deg: 20.0
  - center_m: [3.2, -1.5]      # walks left across the view at 0.1 m/s
    size_m: [0.3, 0.5, 1.2]
    velocity_mps: [0.0, 0.1]
cylinders:
  - center_m: [4.5, -0.3]      # static bin
    radius_m: 0.2
    height_m: 0.8
  - center_m: [5.8, 2.0]       # approaches at 0.1 m/s on the left
    radius_m: 0.25
    height_m: 1.0
    velocity_mps: [-0.1, 0.0]
