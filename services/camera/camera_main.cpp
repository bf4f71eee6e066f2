// xhmap-camera: publishes stereo disparity maps as stereo_msgs/DisparityImage.
#include <utility>

#include "services/camera/camera_node.h"
#include "services/camera/camera_service_options.h"
#include "services/camera/stereo/camera_options.h"
#include "services/common/service/service_main.h"

namespace {

using CameraFile = std::pair<xhmap::stereo::CameraOptions, xhmap::camera::CameraServiceOptions>;

}  // namespace

int main(int argc, char** argv) {
  const xhmap::service::ServiceMainSpec spec{
      "xhmap-camera",
      "usage: xhmap-camera [--config FILE] [--domain N] [--profiles FILE]\n"
      "Publishes 32FC1 disparity maps [px] as stereo_msgs/DisparityImage on rt/stereo/disparity,\n"
      "optionally the rectified left image (mono8) on rt/stereo/left/image_rect, and a status\n"
      "on rt/diagnostics once a second. Sources: scene, files, video, replay (see\n"
      "config/camera.yaml; default --config config/camera.yaml). Exit: 0 stopped or source\n"
      "finished, 1 runtime error, 2 bad arguments or configuration.\n",
      "config/camera.yaml",
      {}};
  return xhmap::service::ServiceMain(
      argc, argv, spec,
      [](const xhmap::config::Dictionary& config, const xhmap::service::CommandLine&) {
        // Relative paths in the camera section are taken from the file's folder.
        return CameraFile{xhmap::stereo::CreateCameraOptions(config.GetDictionary("camera")),
                          xhmap::camera::CreateCameraServiceOptions(config)};
      },
      [](const xhmap::service::DdsOptions& dds, const CameraFile& options,
         const xhmap::service::CommandLine&, xhmap::dds::StopSignal& stop) {
        xhmap::camera::CameraNode node(dds, options.first, options.second);
        return node.Run(stop);
      });
}
