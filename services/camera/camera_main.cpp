// xhmap-camera: publishes stereo disparity maps as stereo_msgs/DisparityImage.
#include "DisparityImagePubSubTypes.h"
#include "services/camera/camera_conversions.h"
#include "services/camera/camera_node.h"
#include "services/camera/camera_service_options.h"
#include "services/camera/media_module.h"
#include "services/camera/stereo/camera_options.h"
#include "services/common/service/replay_node.h"
#include "services/common/service/service_main.h"

namespace {

struct CameraFile {
  xhmap::stereo::CameraOptions camera;
  xhmap::camera::CameraServiceOptions service;
  // Loaded only for file and device sources: the scene runs without it.
  const xhmap::stereo::MediaSources* media = nullptr;
};

}  // namespace

int main(int argc, char** argv) {
  const xhmap::service::ServiceMainSpec spec{
      "xhmap-camera",
      "Publishes 32FC1 disparity maps [px] as stereo_msgs/DisparityImage on rt/stereo/disparity,\n"
      "optionally the rectified left image (mono8) on rt/stereo/left/image_rect, and a status\n"
      "on rt/diagnostics once a second. Sources: scene, files, video, replay (disparity files),\n"
      "mcap (a recording, played as recorded; see config/camera.yaml and the README).\n"
      "Exit: 0 stopped or source finished, 1 runtime error, 2 bad arguments or configuration.",
      "config/camera.yaml",
      {},
      "/xhmap/camera"};
  return xhmap::service::ServiceMain(
      argc, argv, spec,
      [](const xhmap::config::Dictionary& config, const xhmap::service::CommandLine&) {
        // Relative paths in the camera section are taken from the file's folder.
        CameraFile file;
        file.camera = xhmap::stereo::CreateCameraOptions(config.GetDictionary("camera"));
        file.service = xhmap::camera::CreateCameraServiceOptions(config, file.camera);
        // A missing or broken module is a configuration the program cannot
        // serve: exit status 2 with the reason.
        if (xhmap::stereo::NeedsMediaSources(file.camera.source_type)) {
          file.media = &xhmap::camera::LoadMediaModule();
        }
        return file;
      },
      [](const xhmap::service::DdsOptions& dds, const CameraFile& options,
         const xhmap::service::CommandLine&, xhmap::dds::StopSignal& stop) {
        // A recording is played as recorded (same bytes and header stamps),
        // so that the obstacle service pairs each frame with the tilt sample
        // it met live.
        if (xhmap::stereo::IsRecordingPlayback(options.camera.source_type)) {
          xhmap::service::ReplayNode<stereo_msgs::msg::dds_::DisparityImage_PubSubType> node(
              dds, options.camera.mcap,
              {"xhmap-camera", "xhmap_camera", "camera", "stereo/disparity"});
          if (const auto& mounting = options.service.mounting) {
            tf2_msgs::msg::dds_::TFMessage_ transforms;
            xhmap::camera::ToStaticTransformsMessage(options.service.frames, *mounting,
                                                     xhmap::service::WallTime(), transforms);
            node.SendStaticTransforms(transforms);
          }
          return node.Run(stop);
        }
        xhmap::camera::CameraNode node(dds, options.camera, options.service, options.media);
        return node.Run(stop);
      });
}
