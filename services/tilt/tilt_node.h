#ifndef XHMAP_TILT_TILT_NODE_H_
#define XHMAP_TILT_TILT_NODE_H_

#include <memory>

#include "ImuPubSubTypes.h"
#include "TFMessagePubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/ros_graph.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/service/diagnostics.h"
#include "services/common/service/service_options.h"
#include "services/tilt/core/tilt_estimator.h"
#include "services/tilt/core/tilt_options.h"
#include "services/tilt/core/tilt_source.h"

namespace xhmap::tilt {

// The DDS side of the tilt service: reads the source at rate_hz, filters,
// publishes rt/tilt/imu (sensor_data) and rt/diagnostics at 1 Hz, and once
// at start the IMU's static transform on rt/tf_static (map profile:
// transient local, as ROS 2's static broadcaster).
class TiltNode {
 public:
  TiltNode(const service::DdsOptions& dds, const TiltOptions& options);

  // Runs until 'stop' or until a finite source ends. Returns the exit status.
  int Run(dds::StopSignal& stop);

 private:
  void ReportDiagnostics(std::chrono::steady_clock::time_point now);
  void SendStaticTransform();

  TiltOptions options_;
  std::unique_ptr<TiltSource> source_;
  TiltEstimator estimator_;
  dds::Participant participant_;
  dds::RosGraph graph_;  // the node "tilt"; before the endpoints, so it lists them
  dds::Writer<sensor_msgs::msg::dds_::Imu_PubSubType> imu_writer_;
  dds::Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType> tf_static_writer_;
  bool tf_static_sent_ = false;
  service::DiagnosticsPublisher diagnostics_;
  sensor_msgs::msg::dds_::Imu_ message_;

  std::uint64_t published_ = 0;
  std::uint64_t published_at_last_report_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t read_errors_ = 0;
  SampleStatus last_rejection_ = SampleStatus::kOk;
  TiltSample last_;
  std::chrono::steady_clock::time_point last_report_;
};

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_TILT_NODE_H_
