#ifndef XHMAP_OBSTACLE_DETECT_RECORDING_H_
#define XHMAP_OBSTACLE_DETECT_RECORDING_H_

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include <opencv2/core.hpp>

#include "DisparityImagePubSubTypes.h"
#include "ImuPubSubTypes.h"
#include "services/common/geometry/roll_pitch.h"
#include "services/common/geometry/stereo_camera.h"
#include "services/common/mcap/mcap_reader.h"
#include "services/obstacle/obstacle_conversions.h"

namespace xhmap::obstacle {

// Whether a recorded ROS topic name is 'name' ("/stereo/disparity") under
// any namespace ("/robot1/stereo/disparity").
bool IsRecordedTopic(const std::string& topic, const std::string& name);

// The frames of an MCAP recording of xhmap-record (or rosbag2): each
// stereo_msgs/DisparityImage on /stereo/disparity, checked as the obstacle
// service checks a received sample (ViewDisparity, stamp, pixels below
// min_disparity dropped), with the sensor_msgs/Imu samples of /tilt/imu
// recorded before it handed over first. Samples that fail the checks are
// counted and skipped, as the service does.
class RecordingFrames {
 public:
  // Opens 'path'; throws mcap::McapError naming it.
  RecordingFrames(const std::string& path, double cx_px, double cy_px, const FrameLimits& limits,
                  double lowest_counted_px);

  using TiltSink = std::function<void(double stamp_s, const geometry::RollPitch& tilt)>;

  // The next valid frame: 'view' points into this object's copy of the
  // message, valid until the next call. IMU samples before it go to 'tilt'.
  // False at the end of the recording. Throws mcap::McapError for a
  // malformed file.
  bool Next(cv::Mat& view, geometry::StereoIntrinsics& geometry, double& stamp_s,
            const TiltSink& tilt);

  // Samples skipped, by kind (BadSample), over both topics.
  std::uint64_t bad(BadSample kind) const { return bad_[static_cast<std::size_t>(kind)]; }
  std::uint64_t bad_total() const;
  std::uint64_t imu_samples() const { return imu_samples_; }
  // The file ended inside a record (a recorder that was killed).
  bool truncated() const { return reader_.end() == mcap::McapEnd::kTruncated; }
  const std::string& end_detail() const { return reader_.end_detail(); }
  const mcap::McapReader& reader() const { return reader_; }

 private:
  void Count(BadSample kind) { ++bad_[static_cast<std::size_t>(kind)]; }

  mcap::McapReader reader_;
  double cx_px_;
  double cy_px_;
  FrameLimits limits_;
  double lowest_counted_px_;
  mcap::McapMessage message_;
  stereo_msgs::msg::dds_::DisparityImage_ disparity_;
  sensor_msgs::msg::dds_::Imu_ imu_;
  std::array<std::uint64_t, static_cast<std::size_t>(BadSample::kCount)> bad_{};
  std::uint64_t imu_samples_ = 0;
};

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_DETECT_RECORDING_H_
