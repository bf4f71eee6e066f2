#include "services/tilt/tilt_replay_node.h"

#include "services/common/dds/environment.h"
#include "services/tilt/tilt_conversions.h"

namespace xhmap::tilt {

TiltReplayNode::TiltReplayNode(const service::DdsOptions& dds, const TiltOptions& options)
    : options_(options),
      participant_(service::ResolveParticipantOptions(dds, "xhmap_tilt")),
      graph_(participant_, dds::NodeNamespace(dds.ros_namespace), "tilt"),
      imu_writer_(participant_, dds::TopicName(dds.ros_namespace, "tilt/imu"), "sensor_data"),
      tf_static_writer_(participant_, dds::TopicName(dds.ros_namespace, "tf_static"), "map"),
      diagnostics_(participant_, dds::TopicName(dds.ros_namespace, "diagnostics"), "xhmap_tilt",
                   "tilt/mcap"),
      player_(options.source.mcap, imu_writer_, "xhmap-tilt"),
      last_report_(std::chrono::steady_clock::now()) {
  tf2_msgs::msg::dds_::TFMessage_ transforms;
  ToImuTransformMessage(options_, service::WallTime(), transforms);
  tf_static_sent_ = tf_static_writer_.Write(transforms);
}

int TiltReplayNode::Run(dds::StopSignal& stop) {
  return player_.Run(stop, [this](std::chrono::steady_clock::time_point now) {
    if (diagnostics_.Due(now)) ReportDiagnostics(now);
  });
}

void TiltReplayNode::ReportDiagnostics(std::chrono::steady_clock::time_point now) {
  const double dt = std::chrono::duration<double>(now - last_report_).count();
  const std::uint64_t published = player_.counts().published;
  service::Status s;
  player_.AddStatus(s);
  s.Add("frame_id", options_.frame_id);
  s.Add("tf_static", tf_static_sent_ ? "sent" : "not sent");
  s.Add("rate_hz", dt > 0 ? static_cast<double>(published - published_at_last_report_) / dt : 0.0);
  s.Add("published", published);
  s.Add("incompatible_qos", participant_.events().incompatible_qos.load());
  if (!tf_static_sent_) s.Raise(service::Level::kWarn, "static transform not sent");
  diagnostics_.Publish(s, now);
  published_at_last_report_ = published;
  last_report_ = now;
}

}  // namespace xhmap::tilt
