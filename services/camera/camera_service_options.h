#ifndef XHMAP_CAMERA_CAMERA_SERVICE_OPTIONS_H_
#define XHMAP_CAMERA_CAMERA_SERVICE_OPTIONS_H_

#include <optional>
#include <string>

#include "services/camera/stereo/camera_core.h"
#include "services/common/config/dictionary.h"
#include "services/common/geometry/frames.h"
#include "services/common/geometry/stereo_camera.h"

namespace xhmap::camera {

// Frame ids of the camera's tf tree: base -> camera -> optical. Messages
// carry 'optical' (the left camera's optical frame, REP-103).
struct CameraFrames {
  std::string base = geometry::kBaseFrame;
  std::string camera = geometry::kCameraFrame;
  std::string optical = geometry::kLeftOpticalFrame;
};

// Keys of the camera service file's top level (beside dds: and camera:):
//   frames: {base, camera, optical}   frame ids (defaults above)
//   mounting: {height_m, pitch_deg | pitch_rad, roll_deg | roll_rad}
//     how the left camera sits on base_link; a scene source brings its own
//     (the key is then refused). Without a mounting no tf_static is sent.
//   publish_left_image: false
struct CameraServiceOptions {
  CameraFrames frames;
  std::optional<geometry::CameraMounting> mounting;
  bool publish_left_image = false;
};

// Reads the keys above from the root of the service file; 'camera' is the
// camera section already read (its scene holds the scene's mounting). A bad
// key throws config::ConfigError naming it.
CameraServiceOptions CreateCameraServiceOptions(const config::Dictionary& root,
                                                const stereo::CameraOptions& camera);

}  // namespace xhmap::camera

#endif  // XHMAP_CAMERA_CAMERA_SERVICE_OPTIONS_H_
