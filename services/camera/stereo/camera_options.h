#ifndef XHMAP_STEREO_CAMERA_OPTIONS_H_
#define XHMAP_STEREO_CAMERA_OPTIONS_H_

#include <string>

#include "services/camera/stereo/camera_core.h"
#include "services/common/config/dictionary.h"

namespace xhmap::stereo {

// Reads the camera options (schema documented in config/camera.yaml):
//   rate_hz, loop
//   source:      {type: scene | files | video | replay, and the section of
//                 that type: scene {...} | files {...} | video {...} |
//                 replay {...}}
//   camera:      {focal_px, baseline_m, cx_px, cy_px, width, height}
//                (rectified files, video or replay without a calibration)
//   calibration: {format: opencv, file} | {format: ros, left, right}
//                (raw files or video)
//   matcher:     {algorithm: bm | sgbm, num_disparities, block_size, ...}
// Relative paths are taken from the folder of the file being read. Scene
// files and calibration files are loaded here. Every value is range-checked
// and every relation checked; a bad one throws config::ConfigError naming its
// key path. Unknown keys are NOT refused here (the options may sit in a
// larger file): the caller runs CheckAllKeysUsed() on the root.
CameraOptions CreateCameraOptions(const config::Dictionary& dictionary);

// Loads a camera file as above and refuses unknown keys. Throws
// config::ConfigError.
CameraOptions LoadCameraFile(const std::string& path);

// 'path' unchanged when absolute, else relative to the folder of the file
// 'dictionary' was read from (or the working folder for in-memory YAML).
std::string ResolvePath(const config::Dictionary& dictionary, const std::string& path);

// Matcher options alone (the "matcher" section).
MatcherOptions CreateMatcherOptions(const config::Dictionary& dictionary);

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_CAMERA_OPTIONS_H_
