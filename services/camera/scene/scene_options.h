#ifndef XHMAP_SCENE_SCENE_OPTIONS_H_
#define XHMAP_SCENE_SCENE_OPTIONS_H_

#include <string>

#include "services/camera/scene/scene.h"
#include "services/common/config/dictionary.h"

namespace xhmap::scene {

// Reads a scene description (schema in config/scenes/demo.yaml):
//   camera:    {focal_px, baseline_m, cx_px, cy_px, width, height}  (all required)
//   mounting:  {height_m, pitch_rad | pitch_deg, roll_rad | roll_deg,
//               roll_motion: {amplitude_rad | amplitude_deg, frequency_hz,
//                             phase_rad | phase_deg}}              (roll_motion optional)
//   ground:    {segments: [{start_x_m, slope_rad | slope_deg, step_m}],
//               cross_slope_rad | cross_slope_deg, end_x_m}        (optional)
//   noise:     {disparity_sigma_px, dropout_fraction, image_sigma, seed}  (optional)
//   max_range_m                                                        (optional)
//   boxes:     [{center_m: [x, y], size_m: [sx, sy, sz], yaw_rad | yaw_deg,
//                velocity_mps: [vx, vy]}]                              (optional)
//   cylinders: [{center_m: [x, y], radius_m, height_m, velocity_mps: [vx, vy]}]
// Every value is range-checked; a bad one throws config::ConfigError naming
// its key path. Unknown keys are NOT refused here, so a scene can sit inside
// a larger file: the caller runs CheckAllKeysUsed() on the root once it has
// read everything it wants.
SceneOptions CreateSceneOptions(const config::Dictionary& dictionary);

// A 'mounting' section as above: height_m 0.01..10 m (required), pitch
// within +-60 deg, roll within +-90 deg (each 0 when absent). Throws
// config::ConfigError naming the key path.
geometry::CameraMounting CreateMountingOptions(const config::Dictionary& dictionary);

// Loads a scene file as above and refuses unknown keys (CheckAllKeysUsed).
// Throws config::ConfigError.
SceneOptions LoadSceneFile(const std::string& path);

}  // namespace xhmap::scene

#endif  // XHMAP_SCENE_SCENE_OPTIONS_H_
