#ifndef XHMAP_TILT_TILT_REPLAY_NODE_H_
#define XHMAP_TILT_TILT_REPLAY_NODE_H_

#include <chrono>

#include "ImuPubSubTypes.h"
#include "TFMessagePubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/ros_graph.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/service/diagnostics.h"
#include "services/common/service/recording_player.h"
#include "services/common/service/service_options.h"
#include "services/tilt/core/tilt_options.h"

namespace xhmap::tilt {

// The tilt service with source 'mcap': plays a recorded rt/tilt/imu back on
// rt/tilt/imu (sensor_data) as recorded, same bytes and header stamps, each
// sample at its recorded time on the clock the camera's replay of the same
// file uses (mcap::RecordingPlayback: the file's first message and the
// same start rule), so frames and tilt samples arrive in the recorded order.
// Sends its static transform as the live service does and reports on
// rt/diagnostics at 1 Hz (source mcap, the file, progress).
class TiltReplayNode {
 public:
  // Opens the file (throws mcap::McapError) and creates every DDS entity.
  TiltReplayNode(const service::DdsOptions& dds, const TiltOptions& options);

  // Runs until 'stop' or the end of the file (no loop). Returns the exit
  // status.
  int Run(dds::StopSignal& stop);

 private:
  void ReportDiagnostics(std::chrono::steady_clock::time_point now);

  TiltOptions options_;
  dds::Participant participant_;
  dds::RosGraph graph_;  // the node "tilt"; before the endpoints, so it lists them
  dds::Writer<sensor_msgs::msg::dds_::Imu_PubSubType> imu_writer_;
  dds::Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType> tf_static_writer_;
  bool tf_static_sent_ = false;
  service::DiagnosticsPublisher diagnostics_;
  service::RecordingPlayer<sensor_msgs::msg::dds_::Imu_PubSubType> player_;
  std::uint64_t published_at_last_report_ = 0;
  std::chrono::steady_clock::time_point last_report_;
};

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_TILT_REPLAY_NODE_H_
