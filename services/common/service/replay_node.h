#ifndef XHMAP_SERVICE_REPLAY_NODE_H_
#define XHMAP_SERVICE_REPLAY_NODE_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "TFMessagePubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/environment.h"
#include "services/common/dds/ros_graph.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/mcap/recording_playback.h"
#include "services/common/service/diagnostics.h"
#include "services/common/service/recording_player.h"
#include "services/common/service/service_options.h"

namespace xhmap::service {

// Who a replaying service is on DDS.
struct ReplayNodeSpec {
  std::string program;      // for messages: "xhmap-camera"
  std::string participant;  // participant and diagnostics name: "xhmap_camera"
  std::string node;         // ROS node name: "camera"
  std::string topic;        // what it publishes, without rt/: "stereo/disparity"
};

// A service whose source is a recording: plays one topic of it on
// rt/<topic> (sensor_data) with RecordingPlayer (recorded bytes and header
// stamps, recorded timing), announces the ROS node, optionally sends static
// transforms on rt/tf_static (map profile, as the live services do), and
// reports on rt/diagnostics at 1 Hz with hardware id "<node>/mcap".
template <typename PubSubType>
class ReplayNode {
 public:
  // Opens the file (throws mcap::McapError) and creates every DDS entity
  // (throws dds::DdsError).
  ReplayNode(const DdsOptions& dds, const mcap::ReplayOptions& replay, const ReplayNodeSpec& spec)
      : dds_(dds),
        participant_(ResolveParticipantOptions(dds, spec.participant)),
        graph_(participant_, dds::NodeNamespace(dds.ros_namespace), spec.node),
        writer_(participant_, dds::TopicName(dds.ros_namespace, spec.topic), "sensor_data"),
        diagnostics_(participant_, dds::TopicName(dds.ros_namespace, "diagnostics"),
                     spec.participant, spec.node + "/mcap"),
        player_(replay, writer_, spec.program),
        last_report_(std::chrono::steady_clock::now()) {}

  // Sends 'transforms' once on rt/tf_static, kept for readers that join later.
  void SendStaticTransforms(const tf2_msgs::msg::dds_::TFMessage_& transforms) {
    tf_static_writer_ = std::make_unique<dds::Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>>(
        participant_, dds::TopicName(dds_.ros_namespace, "tf_static"), "map");
    tf_static_sent_ = tf_static_writer_->Write(transforms);
  }

  // Runs until 'stop', the end of the file (no loop) or of standard input
  // (step). Returns the exit status.
  int Run(dds::StopSignal& stop) {
    return player_.Run(stop, [this](std::chrono::steady_clock::time_point now) {
      if (diagnostics_.Due(now)) ReportDiagnostics(now);
    });
  }

 private:
  void ReportDiagnostics(std::chrono::steady_clock::time_point now) {
    const double dt = std::chrono::duration<double>(now - last_report_).count();
    const std::uint64_t published = player_.counts().published;
    Status s;
    player_.AddStatus(s);
    s.Add("rate_hz",
          dt > 0 ? static_cast<double>(published - published_at_last_report_) / dt : 0.0);
    s.Add("tf_static", !tf_static_writer_ ? "off" : tf_static_sent_ ? "sent" : "not written");
    s.Add("matched_readers", static_cast<std::uint64_t>(writer_.matched_readers()));
    s.Add("incompatible_qos", participant_.events().incompatible_qos.load());
    if (tf_static_writer_ && !tf_static_sent_)
      s.Raise(Level::kWarn, "static transforms not written");
    diagnostics_.Publish(s, now);
    published_at_last_report_ = published;
    last_report_ = now;
  }

  DdsOptions dds_;
  dds::Participant participant_;
  dds::RosGraph graph_;  // before the endpoints, so it lists them
  dds::Writer<PubSubType> writer_;
  std::unique_ptr<dds::Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>> tf_static_writer_;
  bool tf_static_sent_ = false;
  DiagnosticsPublisher diagnostics_;
  RecordingPlayer<PubSubType> player_;
  std::uint64_t published_at_last_report_ = 0;
  std::chrono::steady_clock::time_point last_report_;
};

}  // namespace xhmap::service

#endif  // XHMAP_SERVICE_REPLAY_NODE_H_
