#include "services/camera/camera_node.h"

#include <iostream>
#include <utility>

#include "services/camera/camera_conversions.h"
#include "services/common/dds/environment.h"
#include "services/common/dds/topic_limits.h"

namespace xhmap::camera {
namespace {

using Clock = std::chrono::steady_clock;

const char* ToString(stereo::SourceType type) {
  switch (type) {
    case stereo::SourceType::kScene:
      return "scene";
    case stereo::SourceType::kFiles:
      return "files";
    case stereo::SourceType::kVideo:
      return "video";
    case stereo::SourceType::kReplay:
      return "replay";
    case stereo::SourceType::kMcap:
      return "mcap";
  }
  return "unknown";
}

// Forwards to the core's source and records how long each Next() took
// [s, added to *busy_s] and when its frame came out [s since the epoch].
class MeteredSource : public stereo::FrameSource {
 public:
  MeteredSource(std::unique_ptr<stereo::FrameSource> inner, double* busy_s, double* delivered_at_s)
      : inner_(std::move(inner)), busy_s_(busy_s), delivered_at_s_(delivered_at_s) {}

  bool Next(stereo::StereoFrame* frame) override {
    // Counted even when the source throws.
    struct Account {
      double* busy_s;
      Clock::time_point start = Clock::now();
      ~Account() { *busy_s += std::chrono::duration<double>(Clock::now() - start).count(); }
    } account{busy_s_};
    const bool more = inner_->Next(frame);
    *delivered_at_s_ = service::WallTime();
    return more;
  }
  std::string Describe() const override { return inner_->Describe(); }
  double disparity_step_px() const override { return inner_->disparity_step_px(); }

 private:
  std::unique_ptr<stereo::FrameSource> inner_;
  double* busy_s_;
  double* delivered_at_s_;
};

std::unique_ptr<stereo::DisparityPipeline> CreateMeteredPipeline(const stereo::CameraOptions& o,
                                                                 const stereo::MediaSources* media,
                                                                 double* busy_s,
                                                                 double* delivered_at_s) {
  return std::make_unique<stereo::DisparityPipeline>(
      std::make_unique<MeteredSource>(stereo::CreateFrameSource(o, media), busy_s, delivered_at_s),
      stereo::PipelineOptionsFor(o));
}

double MeanMs(double total_s, std::uint64_t count) {
  return count > 0 ? 1e3 * total_s / static_cast<double>(count) : 0.0;
}

}  // namespace

CameraNode::CameraNode(const service::DdsOptions& dds, const stereo::CameraOptions& camera,
                       const CameraServiceOptions& options, const stereo::MediaSources* media)
    : camera_(camera),
      options_(options),
      source_kind_(ToString(camera.source_type)),
      pipeline_(CreateMeteredPipeline(camera, media, &source_busy_s_, &delivered_at_s_)),
      participant_(service::ResolveParticipantOptions(dds, "xhmap_camera")),
      graph_(participant_, dds::NodeNamespace(dds.ros_namespace), "camera"),
      disparity_writer_(
          participant_, dds::TopicName(dds.ros_namespace, "stereo/disparity"), "sensor_data",
          dds::DisparitySampleBytes(static_cast<std::uint32_t>(pipeline_->camera().width),
                                    static_cast<std::uint32_t>(pipeline_->camera().height))),
      diagnostics_(participant_, dds::TopicName(dds.ros_namespace, "diagnostics"), "xhmap_camera",
                   "camera/" + source_kind_),
      last_report_(Clock::now()) {
  if (options_.publish_left_image) {
    left_writer_ = std::make_unique<dds::Writer<sensor_msgs::msg::dds_::Image_PubSubType>>(
        participant_, dds::TopicName(dds.ros_namespace, "stereo/left/image_rect"), "sensor_data");
  }
  if (options_.mounting) {
    tf_static_writer_ = std::make_unique<dds::Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>>(
        participant_, dds::TopicName(dds.ros_namespace, "tf_static"), "map");
    tf2_msgs::msg::dds_::TFMessage_ transforms;
    ToStaticTransformsMessage(options_.frames, *options_.mounting, service::WallTime(), transforms);
    // Kept by the writer for readers that join later.
    tf_static_sent_ = tf_static_writer_->Write(transforms);
  } else {
    std::cerr << "xhmap-camera: no mounting configured: no transforms on tf_static\n";
  }
}

int CameraNode::Run(dds::StopSignal& stop) {
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / camera_.rate_hz));
  std::cerr << "xhmap-camera: " << pipeline_->source().Describe() << " at " << camera_.rate_hz
            << " Hz -> " << disparity_writer_.get()->get_topic()->get_name()
            << (left_writer_ ? " and " + left_writer_->get()->get_topic()->get_name() : "") << "\n";
  auto next = Clock::now();
  while (!stop.stopped()) {
    const double busy_before_s = source_busy_s_;
    const Clock::time_point start = Clock::now();
    bool produced = false;
    bool ended = false;
    try {
      produced = pipeline_->Next(&frame_);
      ended = !produced;
    } catch (const stereo::SourceError& e) {
      ++totals_.failed;
      dds::Log().Warn("camera_frame", std::string("no frame: ") + e.what());
    }
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (produced) {
      const double capture_s = source_busy_s_ - busy_before_s;
      ++totals_.frames;
      totals_.capture_s += capture_s;
      totals_.matching_s += elapsed_s - capture_s;
      Publish();
    }
    const auto now = Clock::now();
    if (diagnostics_.Due(now) && now - last_report_ >= std::chrono::seconds(1)) {
      ReportDiagnostics(now);
    }
    if (ended) {
      std::cerr << "xhmap-camera: source finished after " << totals_.published
                << " published frames\n";
      return 0;
    }
    next += period;
    if (next < now) next = now;  // fell behind: do not burst to catch up
    stop.WaitFor(next - now);
  }
  std::cerr << "xhmap-camera: stopped after " << totals_.published << " published frames\n";
  return 0;
}

void CameraNode::Publish() {
  // Stamped when the source delivered the frame, before rectification and
  // matching: the time the scene looked like this.
  ToDisparityImageMessage(frame_, delivered_at_s_, options_.frames.optical, disparity_message_);
  if (disparity_writer_.Write(disparity_message_)) {
    ++totals_.published;
  } else {
    ++totals_.dropped;
  }
  last_valid_fraction_ = frame_.valid_fraction;
  if (left_writer_ && !frame_.left_rectified.empty()) {
    ToMonoImageMessage(frame_.left_rectified, disparity_message_.header(), left_message_);
    if (!left_writer_->Write(left_message_)) ++totals_.dropped;
  }
}

void CameraNode::ReportDiagnostics(Clock::time_point now) {
  const double dt = std::chrono::duration<double>(now - last_report_).count();
  const std::uint64_t frames = totals_.frames - at_last_report_.frames;
  const std::uint64_t published = totals_.published - at_last_report_.published;
  const std::uint64_t failed = totals_.failed - at_last_report_.failed;
  const std::uint64_t dropped = totals_.dropped - at_last_report_.dropped;
  service::Status s;
  s.Add("source", source_kind_);
  s.Add("source_detail", pipeline_->source().Describe());
  s.Add("rate_hz", dt > 0 ? static_cast<double>(published) / dt : 0.0);
  s.Add("target_rate_hz", camera_.rate_hz);
  s.Add("frames_published", totals_.published);
  s.Add("capture_ms_mean", MeanMs(totals_.capture_s - at_last_report_.capture_s, frames));
  s.Add("matching_ms_mean", MeanMs(totals_.matching_s - at_last_report_.matching_s, frames));
  s.Add("failed_frames", totals_.failed);
  s.Add("dropped_frames", totals_.dropped);
  s.Add("valid_fraction", last_valid_fraction_);
  s.Add("left_image", left_writer_ ? "published" : "off");
  s.Add("tf_static", !tf_static_writer_ ? "off (no mounting)"
                     : tf_static_sent_  ? "sent"
                                        : "not written");
  s.Add("frame_id", options_.frames.optical);
  s.Add("matched_readers", static_cast<std::uint64_t>(disparity_writer_.matched_readers()));
  s.Add("incompatible_qos", participant_.events().incompatible_qos.load());
  if (failed > 0) s.Raise(service::Level::kWarn, std::to_string(failed) + " frames failed");
  if (dropped > 0) s.Raise(service::Level::kWarn, std::to_string(dropped) + " samples dropped");
  if (tf_static_writer_ && !tf_static_sent_) {
    s.Raise(service::Level::kWarn, "static transforms not written");
  }
  if (published == 0) s.Raise(service::Level::kError, "no frames in the last second");
  diagnostics_.Publish(s, now);
  at_last_report_ = totals_;
  last_report_ = now;
}

}  // namespace xhmap::camera
