// xhmap-tilt: publishes the robot's roll and pitch as sensor_msgs/Imu.
#include "services/common/service/service_main.h"
#include "services/tilt/core/tilt_options.h"
#include "services/tilt/tilt_node.h"
#include "services/tilt/tilt_replay_node.h"

int main(int argc, char** argv) {
  const xhmap::service::ServiceMainSpec spec{
      "xhmap-tilt",
      "Publishes roll and pitch (REP-103, yaw unknown) as sensor_msgs/Imu on rt/tilt/imu\n"
      "and a status on rt/diagnostics once a second. Sources: simulated, csv, iio,\n"
      "mcap (a recording, played as recorded; see config/tilt.yaml and the README).\n"
      "Exit: 0 stopped, 1 runtime error, 2 bad arguments or configuration.",
      "config/tilt.yaml",
      {},
      "/xhmap/tilt"};
  return xhmap::service::ServiceMain(
      argc, argv, spec,
      [](const xhmap::config::Dictionary& config, const xhmap::service::CommandLine&) {
        return xhmap::tilt::CreateTiltOptions(config.GetDictionary("tilt"));
      },
      [](const xhmap::service::DdsOptions& dds, const xhmap::tilt::TiltOptions& options,
         const xhmap::service::CommandLine&, xhmap::dds::StopSignal& stop) {
        if (options.source.kind == xhmap::tilt::SourceKind::kMcap) {
          xhmap::tilt::TiltReplayNode node(dds, options);
          return node.Run(stop);
        }
        xhmap::tilt::TiltNode node(dds, options);
        return node.Run(stop);
      });
}
