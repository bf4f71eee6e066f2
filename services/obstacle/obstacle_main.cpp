// xhmap-obstacles: the XH-map obstacle service.
#include <stdexcept>

#include "services/common/service/service_main.h"
#include "services/obstacle/obstacle_node.h"
#include "services/obstacle/obstacle_options.h"

int main(int argc, char** argv) {
  const xhmap::service::ServiceMainSpec spec{
      "xhmap-obstacles",
      "Reads stereo_msgs/DisparityImage on rt/stereo/disparity and sensor_msgs/Imu on\n"
      "rt/tilt/imu, runs the XH-map pipeline and the UKF tracker, and publishes\n"
      "nav_msgs/OccupancyGrid on rt/obstacles/grid (transient local), the XH-map on\n"
      "rt/obstacles/xhmap, tracks on rt/obstacles/tracks and a status on rt/diagnostics.\n"
      "Exit: 0 stopped, 1 runtime error or failed calibration, 2 bad arguments or\n"
      "configuration.",
      "config/obstacle.yaml",
      {{"--calibrate",
        "collect N frames of an empty floor (default: obstacle.calibration.frames), fit "
        "the floor band, write obstacle.calibration.output and exit"}},
      "/xhmap/obstacles"};
  return xhmap::service::ServiceMain(
      argc, argv, spec,
      [](const xhmap::config::Dictionary& config, const xhmap::service::CommandLine& cli) {
        auto options = xhmap::obstacle::CreateObstacleServiceOptions(
            config.GetDictionary("obstacle"), xhmap::obstacle::DirectoryOf(cli.config_path));
        if (cli.extra == "--calibrate") {
          if (cli.extra_count > 0) options.calibration.frames = cli.extra_count;
          if (options.calibration.output_path.empty()) {
            throw std::invalid_argument(
                "--calibrate needs obstacle.calibration.output in the configuration");
          }
        }
        return options;
      },
      [](const xhmap::service::DdsOptions& dds,
         const xhmap::obstacle::ObstacleServiceOptions& options,
         const xhmap::service::CommandLine& cli, xhmap::dds::StopSignal& stop) {
        xhmap::obstacle::ObstacleNode node(dds, options);
        return cli.extra == "--calibrate" ? node.Calibrate(stop) : node.Run(stop);
      });
}
