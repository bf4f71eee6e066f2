#ifndef XHMAP_OBSTACLE_OBSTACLE_NODE_H_
#define XHMAP_OBSTACLE_OBSTACLE_NODE_H_

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>

#include "DisparityImagePubSubTypes.h"
#include "ImagePubSubTypes.h"
#include "ImuPubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "XHMapPubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/ros_graph.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/service/diagnostics.h"
#include "services/common/service/service_options.h"
#include "services/obstacle/frame_processor.h"
#include "services/obstacle/obstacle_conversions.h"
#include "services/obstacle/obstacle_options.h"

namespace xhmap::obstacle {

// The limits of the service's readers, from the configuration.
dds::ReaderLimits DisparityReaderLimits(const InputLimits& limits);
dds::ReaderLimits ImuReaderLimits(const InputLimits& limits);

// The DDS side of the obstacle service. Reads rt/stereo/disparity and
// rt/tilt/imu (sensor_data), validates every sample, hands each valid frame
// to the FrameProcessor (tilt pairing, XH-map pipeline, tracker, messages),
// and publishes rt/obstacles/grid (map), rt/obstacles/xhmap and
// rt/obstacles/tracks (default) and rt/diagnostics at 1 Hz. All processing
// runs on the caller's thread.
class ObstacleNode {
 public:
  ObstacleNode(const service::DdsOptions& dds, const ObstacleServiceOptions& options);

  // Serves until 'stop'. Returns the exit status.
  int Run(dds::StopSignal& stop);

  // Collects 'frames' valid disparity frames, fits the floor band, writes
  // it to options.calibration.output_path. First waits a few seconds for a
  // tilt stream to be discovered. The tilt recorded is the mean IMU tilt of
  // the frames paired with a live sample (as Run pairs them), or level when
  // no frame had one; stdout says which. Returns the exit status (0 ok, 1 no
  // floor or stopped early).
  int Calibrate(dds::StopSignal& stop);

 private:
  void DrainImu();
  // Takes the newest valid disparity frame into 'disparity_'; false if none.
  bool TakeFrame(cv::Mat& view, geometry::StereoIntrinsics& geometry, double& stamp_s);
  void ProcessFrame(const cv::Mat& view, const geometry::StereoIntrinsics& geometry,
                    double stamp_s);
  // Samples a reader's type support dropped, as counted at the last look.
  struct ReaderDrops {
    std::uint64_t malformed = 0;
    std::uint64_t oversized = 0;
  };
  void CountBad(BadSample kind, const char* topic, std::uint64_t count = 1);
  // Adds what 'reader' dropped since 'seen' to the bad samples of 'topic'.
  template <typename Reader>
  void CountDropped(const Reader& reader, const char* topic, ReaderDrops& seen);
  void ReportDiagnostics(std::chrono::steady_clock::time_point now);

  ObstacleServiceOptions options_;
  service::DdsOptions dds_;
  FrameProcessor processor_;
  // [px] pixels below a frame's min_disparity are zeroed only when that is
  // above this (LowestCountedDisparityPx).
  double lowest_counted_px_;
  dds::Participant participant_;
  dds::RosGraph graph_;  // the node "obstacles"; before the endpoints, so it lists them
  // The two readers, made again when the process holds more memory than
  // limits.max_resident_mb (see KeepMemoryBounded).
  struct Inputs {
    Inputs(dds::Participant& participant, const service::DdsOptions& dds,
           const InputLimits& limits);
    dds::Reader<stereo_msgs::msg::dds_::DisparityImage_PubSubType> disparity;
    dds::Reader<sensor_msgs::msg::dds_::Imu_PubSubType> imu;
  };
  // Wakes a thread waiting on the readers (stop).
  void InterruptInputs();
  // Fast DDS 2.9 keeps, per remote writer, the buffer of a fragmented
  // sample it never completed (as big as the sample claimed, up to 4 GiB),
  // also after that writer is gone; deleting the reader is the only way to
  // free it. Over the memory limit, the readers are made again.
  void KeepMemoryBounded();
  dds::Writer<nav_msgs::msg::dds_::OccupancyGrid_PubSubType> grid_writer_;
  dds::Writer<xhmap_msgs::msg::dds_::XHMap_PubSubType> xhmap_writer_;
  dds::Writer<xhmap_msgs::msg::dds_::ObstacleArray_PubSubType> tracks_writer_;
  dds::Writer<sensor_msgs::msg::dds_::Image_PubSubType> disc_map_writer_;
  service::DiagnosticsPublisher diagnostics_;
  std::mutex inputs_mutex_;  // held while inputs_ is replaced or interrupted
  std::unique_ptr<Inputs> inputs_;
  std::uint64_t reader_resets_ = 0;

  // Incoming message buffers, reused every frame.
  stereo_msgs::msg::dds_::DisparityImage_ disparity_[2];
  int current_ = 0;  // which of disparity_ holds the newest valid frame
  sensor_msgs::msg::dds_::Imu_ imu_;

  // Counters for diagnostics (the per-frame ones are the processor's).
  std::uint64_t frames_at_report_ = 0;
  std::uint64_t births_at_report_ = 0;
  std::uint64_t deaths_at_report_ = 0;
  std::uint64_t dropped_ = 0;  // valid frames superseded before processing
  std::array<std::uint64_t, static_cast<int>(BadSample::kCount)> bad_disparity_{};
  std::array<std::uint64_t, static_cast<int>(BadSample::kCount)> bad_imu_{};
  ReaderDrops disparity_drops_;
  ReaderDrops imu_drops_;
  double latency_sum_s_ = 0.0;
  double processing_sum_s_ = 0.0;
  std::uint64_t latency_count_ = 0;
  std::chrono::steady_clock::time_point last_report_;
  bool reported_tilt_live_ = false;  // the 'tilt' value of the last report
};

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_OBSTACLE_NODE_H_
