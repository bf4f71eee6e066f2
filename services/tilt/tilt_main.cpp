// xhmap-tilt: publishes the robot's roll and pitch as sensor_msgs/Imu.
#include "ImuPubSubTypes.h"
#include "services/common/service/replay_node.h"
#include "services/common/service/service_main.h"
#include "services/tilt/core/tilt_options.h"
#include "services/tilt/tilt_conversions.h"
#include "services/tilt/tilt_node.h"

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
        // A recording is played as recorded, on the clock the camera's
        // replay of the same file uses (mcap::RecordingPlayback).
        if (options.source.kind == xhmap::tilt::SourceKind::kMcap) {
          xhmap::service::ReplayNode<sensor_msgs::msg::dds_::Imu_PubSubType> node(
              dds, options.source.mcap, {"xhmap-tilt", "xhmap_tilt", "tilt", "tilt/imu"});
          tf2_msgs::msg::dds_::TFMessage_ transforms;
          xhmap::tilt::ToImuTransformMessage(options, xhmap::service::WallTime(), transforms);
          node.SendStaticTransforms(transforms);
          return node.Run(stop);
        }
        xhmap::tilt::TiltNode node(dds, options);
        return node.Run(stop);
      });
}
