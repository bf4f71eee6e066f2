// xhmap-camera: publishes stereo disparity maps as stereo_msgs/DisparityImage.
#include <iostream>

#include "services/camera/camera_node.h"
#include "services/camera/stereo/camera_options.h"
#include "services/common/config/dictionary.h"
#include "services/common/service/service_options.h"

namespace {

constexpr const char* kUsage =
    "usage: xhmap-camera [--config FILE] [--domain N] [--profiles FILE]\n"
    "Publishes 32FC1 disparity maps [px] as stereo_msgs/DisparityImage on rt/stereo/disparity,\n"
    "optionally the rectified left image (mono8) on rt/stereo/left/image_rect, and a status\n"
    "on rt/diagnostics once a second. Sources: scene, files, video, replay (see\n"
    "config/camera.yaml; default --config config/camera.yaml). Exit: 0 stopped or source\n"
    "finished, 1 runtime error, 2 bad arguments or configuration.\n";

}  // namespace

int main(int argc, char** argv) {
  xhmap::dds::StopSignal stop;
  xhmap::service::CommandLine cli;
  xhmap::service::DdsOptions dds;
  xhmap::stereo::CameraOptions camera;
  xhmap::camera::CameraServiceOptions options;
  try {
    cli = xhmap::service::ParseCommandLine(argc, argv, "config/camera.yaml");
    if (cli.help) {
      std::cout << kUsage;
      return 0;
    }
    const auto config = xhmap::config::Dictionary::LoadFile(cli.config_path);
    if (const auto d = config.GetOptionalDictionary("dds"))
      dds = xhmap::service::CreateDdsOptions(*d);
    options = xhmap::camera::CreateCameraServiceOptions(config);
    // Relative paths in this section are taken from the config file's folder.
    camera = xhmap::stereo::CreateCameraOptions(config.GetDictionary("camera"));
    config.CheckAllKeysUsed();
  } catch (const std::exception& e) {
    std::cerr << "xhmap-camera: " << e.what() << "\n" << kUsage;
    return 2;
  }
  if (!cli.profiles_file.empty()) dds.profiles_file = cli.profiles_file;
  if (cli.domain_id >= 0) dds.domain_id = cli.domain_id;
  try {
    xhmap::camera::CameraNode node(dds, camera, options);
    return node.Run(stop);
  } catch (const std::exception& e) {
    std::cerr << "xhmap-camera: " << e.what() << "\n";
    return 1;
  }
}
