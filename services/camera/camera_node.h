#ifndef XHMAP_CAMERA_CAMERA_NODE_H_
#define XHMAP_CAMERA_CAMERA_NODE_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "DisparityImagePubSubTypes.h"
#include "ImagePubSubTypes.h"
#include "TFMessagePubSubTypes.h"
#include "services/camera/camera_service_options.h"
#include "services/camera/stereo/camera_core.h"
#include "services/common/config/dictionary.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/ros_graph.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/service/diagnostics.h"
#include "services/common/service/service_options.h"

namespace xhmap::camera {

// The DDS side of the camera service: pulls disparity frames from the core at
// rate_hz and publishes rt/stereo/disparity (sensor_data), optionally
// rt/stereo/left/image_rect (sensor_data), and rt/diagnostics at 1 Hz; with
// a mounting, once at start its static transforms on rt/tf_static (map
// profile: reliable, transient local, keep last 1, as ROS 2's static
// broadcaster), which late joiners such as RViz still receive. Messages are
// in the left optical frame (CameraServiceOptions::frames).
class CameraNode {
 public:
  // Opens the source (throws stereo::SourceError when it cannot be opened)
  // and creates every DDS entity (throws dds::DdsError). 'media' opens file
  // and device sources (may be null for the scene; see media_module.h).
  CameraNode(const service::DdsOptions& dds, const stereo::CameraOptions& camera,
             const CameraServiceOptions& options, const stereo::MediaSources* media);

  // Runs until 'stop' or until a finite, non-looping source ends. Returns the
  // exit status.
  int Run(dds::StopSignal& stop);

 private:
  void Publish();
  void ReportDiagnostics(std::chrono::steady_clock::time_point now);

  stereo::CameraOptions camera_;
  CameraServiceOptions options_;
  std::string source_kind_;
  // Filled by the wrapper the node puts around the core's frame source, so
  // that capture is told apart from matching and stamped when it happens.
  double source_busy_s_ = 0.0;   // [s] spent inside the source's Next(), in total
  double delivered_at_s_ = 0.0;  // [s since the epoch] when the last frame came out
  std::unique_ptr<stereo::DisparityPipeline> pipeline_;
  dds::Participant participant_;
  dds::RosGraph graph_;  // the node "camera"; before the endpoints, so it lists them
  dds::Writer<stereo_msgs::msg::dds_::DisparityImage_PubSubType> disparity_writer_;
  std::unique_ptr<dds::Writer<sensor_msgs::msg::dds_::Image_PubSubType>> left_writer_;
  std::unique_ptr<dds::Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>> tf_static_writer_;
  bool tf_static_sent_ = false;
  service::DiagnosticsPublisher diagnostics_;
  stereo::DisparityFrame frame_;
  stereo_msgs::msg::dds_::DisparityImage_ disparity_message_;
  sensor_msgs::msg::dds_::Image_ left_message_;

  // Totals since start, and their values at the last report.
  struct Counters {
    std::uint64_t frames = 0;     // produced by the pipeline
    std::uint64_t published = 0;  // disparity samples written
    std::uint64_t dropped = 0;    // samples DDS refused to write
    std::uint64_t failed = 0;     // frames the source or matcher could not produce
    double capture_s = 0.0;       // [s] inside the source
    double matching_s = 0.0;      // [s] rectification and matching
  };
  Counters totals_;
  Counters at_last_report_;
  double last_valid_fraction_ = 0.0;
  std::chrono::steady_clock::time_point last_report_;
};

}  // namespace xhmap::camera

#endif  // XHMAP_CAMERA_CAMERA_NODE_H_
