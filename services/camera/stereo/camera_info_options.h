#ifndef XHMAP_STEREO_CAMERA_INFO_OPTIONS_H_
#define XHMAP_STEREO_CAMERA_INFO_OPTIONS_H_

#include <string>

#include "services/camera/stereo/camera_info.h"
#include "services/camera/stereo/rectifier.h"
#include "services/common/config/dictionary.h"

namespace xhmap::stereo {

// Reads the keys of CameraInfo (camera_info.h); throws config::ConfigError
// naming the key. Unknown keys are left for the caller's CheckAllKeysUsed().
CameraInfo CreateCameraInfo(const config::Dictionary& dictionary);

// Loads one camera_info file and refuses unknown keys.
CameraInfo LoadCameraInfoFile(const std::string& path);

// Both files, combined; throws config::ConfigError naming the file.
StereoCalibration LoadRosStereoCalibration(const std::string& left_path,
                                           const std::string& right_path);

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_CAMERA_INFO_OPTIONS_H_
