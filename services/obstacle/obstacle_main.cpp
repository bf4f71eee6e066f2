// xhmap-obstacles: the XH-map obstacle service.
#include <iostream>

#include "services/common/config/dictionary.h"
#include "services/common/service/service_options.h"
#include "services/obstacle/obstacle_node.h"
#include "services/obstacle/obstacle_options.h"

namespace {

constexpr const char* kUsage =
    "usage: xhmap-obstacles [--config FILE] [--domain N] [--profiles FILE] [--calibrate [N]]\n"
    "Reads stereo_msgs/DisparityImage on rt/stereo/disparity and sensor_msgs/Imu on\n"
    "rt/tilt/imu, runs the XH-map pipeline and the UKF tracker, and publishes\n"
    "nav_msgs/OccupancyGrid on rt/obstacles/grid (transient local), the XH-map on\n"
    "rt/obstacles/xhmap, tracks on rt/obstacles/tracks and a status on rt/diagnostics.\n"
    "--calibrate [N]: collect N frames of an empty floor (default: obstacle.calibration.\n"
    "frames), fit the floor band and write obstacle.calibration.output, then exit.\n"
    "Exit: 0 stopped, 1 runtime error or failed calibration, 2 bad arguments or\n"
    "configuration.\n";

}  // namespace

int main(int argc, char** argv) {
  xhmap::dds::StopSignal stop;
  xhmap::service::CommandLine cli;
  xhmap::service::DdsOptions dds;
  xhmap::obstacle::ObstacleServiceOptions options;
  try {
    cli = xhmap::service::ParseCommandLine(argc, argv, "config/obstacle.yaml", {"--calibrate"});
    if (cli.help) {
      std::cout << kUsage;
      return 0;
    }
    const auto config = xhmap::config::Dictionary::LoadFile(cli.config_path);
    if (const auto d = config.GetOptionalDictionary("dds"))
      dds = xhmap::service::CreateDdsOptions(*d);
    options = xhmap::obstacle::CreateObstacleServiceOptions(
        config.GetDictionary("obstacle"), xhmap::obstacle::DirectoryOf(cli.config_path));
    config.CheckAllKeysUsed();
    if (cli.extra == "--calibrate") {
      if (cli.extra_count > 0) options.calibration.frames = cli.extra_count;
      if (options.calibration.output_path.empty()) {
        throw std::invalid_argument(
            "--calibrate needs obstacle.calibration.output in the configuration");
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "xhmap-obstacles: " << e.what() << "\n" << kUsage;
    return 2;
  }
  if (!cli.profiles_file.empty()) dds.profiles_file = cli.profiles_file;
  if (cli.domain_id >= 0) dds.domain_id = cli.domain_id;
  try {
    xhmap::obstacle::ObstacleNode node(dds, options);
    return cli.extra == "--calibrate" ? node.Calibrate(stop) : node.Run(stop);
  } catch (const std::exception& e) {
    std::cerr << "xhmap-obstacles: " << e.what() << "\n";
    return 1;
  }
}
