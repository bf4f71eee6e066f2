#include "services/camera/camera_service_options.h"

#include "services/camera/scene/scene_options.h"
#include "services/common/config/frame_id_option.h"

namespace xhmap::camera {

CameraServiceOptions CreateCameraServiceOptions(const config::Dictionary& root,
                                                const stereo::CameraOptions& camera) {
  CameraServiceOptions o;
  if (const auto frames = root.GetOptionalDictionary("frames")) {
    o.frames.base = config::GetFrameId(*frames, "base", o.frames.base);
    o.frames.camera = config::GetFrameId(*frames, "camera", o.frames.camera);
    o.frames.optical = config::GetFrameId(*frames, "optical", o.frames.optical);
    if (o.frames.base == o.frames.camera || o.frames.camera == o.frames.optical ||
        o.frames.base == o.frames.optical) {
      throw root.Error("frames", "expected three different frame ids, got base '" + o.frames.base +
                                     "', camera '" + o.frames.camera + "', optical '" +
                                     o.frames.optical + "'");
    }
  }
  if (camera.source_type == stereo::SourceType::kScene) {
    if (root.Has("mounting")) {
      throw root.Error("mounting", "not with a scene source: the scene file's mounting is used");
    }
    o.mounting = camera.scene.mounting;
  } else if (const auto mounting = root.GetOptionalDictionary("mounting")) {
    o.mounting = scene::CreateMountingOptions(*mounting);
  }
  o.publish_left_image = root.GetBool("publish_left_image", o.publish_left_image);
  return o;
}

}  // namespace xhmap::camera
