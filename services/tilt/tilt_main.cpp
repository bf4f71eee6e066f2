// xhmap-tilt: publishes the robot's roll and pitch as sensor_msgs/Imu.
#include <iostream>

#include "services/common/config/dictionary.h"
#include "services/common/service/service_options.h"
#include "services/tilt/core/tilt_options.h"
#include "services/tilt/tilt_node.h"

namespace {

constexpr const char* kUsage =
    "usage: xhmap-tilt [--config FILE] [--domain N] [--profiles FILE]\n"
    "Publishes roll and pitch (REP-103, yaw unknown) as sensor_msgs/Imu on rt/tilt/imu\n"
    "and a status on rt/diagnostics once a second. Sources: simulated, csv, iio\n"
    "(see config/tilt.yaml). Exit: 0 stopped, 1 runtime error, 2 bad arguments or\n"
    "configuration.\n";

}  // namespace

int main(int argc, char** argv) {
  xhmap::dds::StopSignal stop;
  xhmap::service::CommandLine cli;
  xhmap::service::DdsOptions dds;
  xhmap::tilt::TiltOptions options;
  try {
    cli = xhmap::service::ParseCommandLine(argc, argv, "config/tilt.yaml");
    if (cli.help) {
      std::cout << kUsage;
      return 0;
    }
    const auto config = xhmap::config::Dictionary::LoadFile(cli.config_path);
    if (const auto d = config.GetOptionalDictionary("dds"))
      dds = xhmap::service::CreateDdsOptions(*d);
    options = xhmap::tilt::CreateTiltOptions(config.GetDictionary("tilt"));
    config.CheckAllKeysUsed();
  } catch (const std::exception& e) {
    std::cerr << "xhmap-tilt: " << e.what() << "\n" << kUsage;
    return 2;
  }
  if (!cli.profiles_file.empty()) dds.profiles_file = cli.profiles_file;
  if (cli.domain_id >= 0) dds.domain_id = cli.domain_id;
  try {
    xhmap::tilt::TiltNode node(dds, options);
    return node.Run(stop);
  } catch (const std::exception& e) {
    std::cerr << "xhmap-tilt: " << e.what() << "\n";
    return 1;
  }
}
