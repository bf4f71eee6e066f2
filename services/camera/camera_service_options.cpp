#include "services/camera/camera_service_options.h"

namespace xhmap::camera {

CameraServiceOptions CreateCameraServiceOptions(const config::Dictionary& root) {
  CameraServiceOptions o;
  o.frame_id = root.GetString("frame_id", o.frame_id);
  if (o.frame_id.empty()) throw root.Error("frame_id", "got '', expected a non-empty frame name");
  o.publish_left_image = root.GetBool("publish_left_image", o.publish_left_image);
  return o;
}

}  // namespace xhmap::camera
