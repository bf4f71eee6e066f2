#ifndef XHMAP_CAMERA_CAMERA_SERVICE_OPTIONS_H_
#define XHMAP_CAMERA_CAMERA_SERVICE_OPTIONS_H_

#include <string>

#include "services/common/config/dictionary.h"

namespace xhmap::camera {

// Keys of the camera service file's top level (beside dds: and camera:).
struct CameraServiceOptions {
  std::string frame_id = "stereo_left";
  bool publish_left_image = false;
};

// Reads the keys above from the root of the service file; a bad one throws
// config::ConfigError naming it.
CameraServiceOptions CreateCameraServiceOptions(const config::Dictionary& root);

}  // namespace xhmap::camera

#endif  // XHMAP_CAMERA_CAMERA_SERVICE_OPTIONS_H_
