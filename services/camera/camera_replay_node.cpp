#include "services/camera/camera_replay_node.h"

#include <iostream>

#include "services/camera/camera_conversions.h"
#include "services/common/dds/environment.h"

namespace xhmap::camera {

CameraReplayNode::CameraReplayNode(const service::DdsOptions& dds,
                                   const mcap::ReplayOptions& replay,
                                   const CameraServiceOptions& options)
    : options_(options),
      participant_(service::ResolveParticipantOptions(dds, "xhmap_camera")),
      graph_(participant_, dds::NodeNamespace(dds.ros_namespace), "camera"),
      disparity_writer_(participant_, dds::TopicName(dds.ros_namespace, "stereo/disparity"),
                        "sensor_data"),
      diagnostics_(participant_, dds::TopicName(dds.ros_namespace, "diagnostics"), "xhmap_camera",
                   "camera/mcap"),
      player_(replay, disparity_writer_, "xhmap-camera"),
      last_report_(std::chrono::steady_clock::now()) {
  if (options_.mounting) {
    tf_static_writer_ = std::make_unique<dds::Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>>(
        participant_, dds::TopicName(dds.ros_namespace, "tf_static"), "map");
    tf2_msgs::msg::dds_::TFMessage_ transforms;
    ToStaticTransformsMessage(options_.frames, *options_.mounting, service::WallTime(), transforms);
    tf_static_sent_ = tf_static_writer_->Write(transforms);
  }
}

int CameraReplayNode::Run(dds::StopSignal& stop) {
  return player_.Run(stop, [this](std::chrono::steady_clock::time_point now) {
    if (diagnostics_.Due(now) && now - last_report_ >= std::chrono::seconds(1)) {
      ReportDiagnostics(now);
    }
  });
}

void CameraReplayNode::ReportDiagnostics(std::chrono::steady_clock::time_point now) {
  const double dt = std::chrono::duration<double>(now - last_report_).count();
  const std::uint64_t published = player_.counts().published;
  service::Status s;
  player_.AddStatus(s);
  s.Add("rate_hz", dt > 0 ? static_cast<double>(published - published_at_last_report_) / dt : 0.0);
  s.Add("frames_published", published);
  s.Add("tf_static", !tf_static_writer_ ? "off (no mounting)"
                     : tf_static_sent_  ? "sent"
                                        : "not written");
  s.Add("matched_readers", static_cast<std::uint64_t>(disparity_writer_.matched_readers()));
  s.Add("incompatible_qos", participant_.events().incompatible_qos.load());
  diagnostics_.Publish(s, now);
  published_at_last_report_ = published;
  last_report_ = now;
}

}  // namespace xhmap::camera
