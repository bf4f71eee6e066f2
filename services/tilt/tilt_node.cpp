#include "services/tilt/tilt_node.h"

#include <cmath>
#include <iostream>

#include "services/common/dds/environment.h"
#include "services/common/geometry/angles.h"
#include "services/tilt/tilt_conversions.h"

namespace xhmap::tilt {

TiltNode::TiltNode(const service::DdsOptions& dds, const TiltOptions& options)
    : options_(options),
      source_(CreateTiltSource(options.source)),
      estimator_(options.estimator),
      participant_(service::ResolveParticipantOptions(dds, "xhmap_tilt")),
      graph_(participant_, dds::NodeNamespace(dds.ros_namespace), "tilt"),
      imu_writer_(participant_, dds::TopicName(dds.ros_namespace, "tilt/imu"), "sensor_data"),
      tf_static_writer_(participant_, dds::TopicName(dds.ros_namespace, "tf_static"), "map"),
      diagnostics_(participant_, dds::TopicName(dds.ros_namespace, "diagnostics"), "xhmap_tilt",
                   std::string("tilt/") + ToString(options.source.kind)),
      last_report_(std::chrono::steady_clock::now()) {
  SendStaticTransform();
}

void TiltNode::SendStaticTransform() {
  tf2_msgs::msg::dds_::TFMessage_ transforms;
  ToImuTransformMessage(options_, service::WallTime(), transforms);
  tf_static_sent_ = tf_static_writer_.Write(transforms);
}

int TiltNode::Run(dds::StopSignal& stop) {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / options_.rate_hz));
  auto next = std::chrono::steady_clock::now();
  while (!stop.stopped()) {
    const double now_s = service::WallTime();
    try {
      if (const auto raw = source_->Next(now_s)) {
        TiltSample filtered;
        const SampleStatus status = estimator_.Update(*raw, &filtered);
        if (status == SampleStatus::kOk) {
          ToImuMessage(filtered, now_s, options_.frame_id, message_);
          if (imu_writer_.Write(message_)) ++published_;
          last_ = filtered;
        } else {
          ++rejected_;
          last_rejection_ = status;
          dds::Log().Warn("tilt_rejected", std::string("tilt sample refused: ") + ToString(status));
        }
      }
    } catch (const TiltSourceError& e) {
      ++read_errors_;
      dds::Log().Warn("tilt_read", std::string("tilt source: ") + e.what());
    }
    const auto now = std::chrono::steady_clock::now();
    if (diagnostics_.Due(now)) ReportDiagnostics(now);
    if (source_->Finished()) {
      std::cerr << "xhmap-tilt: source finished after " << published_ << " samples\n";
      return 0;
    }
    next += period;
    if (next < now) next = now;  // fell behind: do not burst to catch up
    stop.WaitFor(next - now);
  }
  return 0;
}

void TiltNode::ReportDiagnostics(std::chrono::steady_clock::time_point now) {
  const double dt = std::chrono::duration<double>(now - last_report_).count();
  service::Status s;
  s.Add("source", ToString(options_.source.kind));
  s.Add("frame_id", options_.frame_id);
  if (!tf_static_sent_) SendStaticTransform();  // a failed first write is tried again
  s.Add("tf_static", tf_static_sent_ ? "sent" : "not sent");
  s.Add("rate_hz", dt > 0 ? (published_ - published_at_last_report_) / dt : 0.0);
  s.Add("published", published_);
  s.Add("rejected", rejected_);
  s.Add("read_errors", read_errors_);
  s.Add("roll_deg", geometry::DegreesFromRadians(last_.roll_rad));
  s.Add("pitch_deg", geometry::DegreesFromRadians(last_.pitch_rad));
  s.Add("incompatible_qos", participant_.events().incompatible_qos.load());
  if (!tf_static_sent_) s.Raise(service::Level::kWarn, "static transform not sent");
  if (read_errors_ > 0) s.Raise(service::Level::kWarn, "source read errors");
  if (rejected_ > 0) {
    s.Raise(service::Level::kWarn,
            std::string("samples refused (last: ") + ToString(last_rejection_) + ")");
  }
  if (published_ == published_at_last_report_) s.Raise(service::Level::kError, "no samples");
  diagnostics_.Publish(s, now);
  published_at_last_report_ = published_;
  last_report_ = now;
}

}  // namespace xhmap::tilt
