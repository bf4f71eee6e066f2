#ifndef XHMAP_CAMERA_CAMERA_REPLAY_NODE_H_
#define XHMAP_CAMERA_CAMERA_REPLAY_NODE_H_

#include <chrono>
#include <memory>

#include "DisparityImagePubSubTypes.h"
#include "TFMessagePubSubTypes.h"
#include "services/camera/camera_service_options.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/ros_graph.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/mcap/recording_playback.h"
#include "services/common/service/diagnostics.h"
#include "services/common/service/recording_player.h"
#include "services/common/service/service_options.h"

namespace xhmap::camera {

// The camera service with source.type 'mcap': plays a recorded
// rt/stereo/disparity back on rt/stereo/disparity (sensor_data), as
// recorded: same bytes, same header stamps, each frame at its recorded time
// (or one per line on standard input with step), and reports on
// rt/diagnostics at 1 Hz (source mcap, the file, progress). The stamps are
// kept so that the obstacle service pairs each frame with the same tilt
// sample as when it was recorded (it takes the newest IMU sample not after
// the frame's stamp, and refuses only stamps ahead of its clock); a tilt
// service replaying the same file with the same start rule plays the IMU
// samples in step. With a mounting it sends the static transforms as the
// live camera does.
class CameraReplayNode {
 public:
  // Opens the file (throws mcap::McapError) and creates every DDS entity
  // (throws dds::DdsError).
  CameraReplayNode(const service::DdsOptions& dds, const mcap::ReplayOptions& replay,
                   const CameraServiceOptions& options);

  // Runs until 'stop', the end of the file (no loop) or of standard input
  // (step). Returns the exit status.
  int Run(dds::StopSignal& stop);

 private:
  void ReportDiagnostics(std::chrono::steady_clock::time_point now);

  CameraServiceOptions options_;
  dds::Participant participant_;
  dds::RosGraph graph_;  // the node "camera"; before the endpoints, so it lists them
  dds::Writer<stereo_msgs::msg::dds_::DisparityImage_PubSubType> disparity_writer_;
  std::unique_ptr<dds::Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>> tf_static_writer_;
  bool tf_static_sent_ = false;
  service::DiagnosticsPublisher diagnostics_;
  service::RecordingPlayer<stereo_msgs::msg::dds_::DisparityImage_PubSubType> player_;
  std::uint64_t published_at_last_report_ = 0;
  std::chrono::steady_clock::time_point last_report_;
};

}  // namespace xhmap::camera

#endif  // XHMAP_CAMERA_CAMERA_REPLAY_NODE_H_
