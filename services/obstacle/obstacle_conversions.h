#ifndef XHMAP_OBSTACLE_OBSTACLE_CONVERSIONS_H_
#define XHMAP_OBSTACLE_OBSTACLE_CONVERSIONS_H_

#include <string>

#include <opencv2/core.hpp>

#include "DisparityImagePubSubTypes.h"
#include "ImagePubSubTypes.h"
#include "ImuPubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "services/common/geometry/roll_pitch.h"
#include "services/common/geometry/stereo_camera.h"
#include "services/obstacle/input_limits.h"
#include "services/obstacle/tracking/tracker.h"
#include "services/obstacle/xh/xh_types.h"

// The one place that knows the DDS message types of the obstacle service:
// validation of what arrives, and conversion of what the pipeline produces.
namespace xhmap::obstacle {

// Why an incoming sample was refused (DESIGN.md "Bad input").
enum class BadSample {
  kNone = 0,
  kEncoding,     // not 32FC1 / 8UC1 (mono8), or big-endian floats
  kDimensions,   // zero or absurd width/height, step smaller than a row
  kDataSize,     // data shorter than step * height
  kGeometry,     // f or baseline not positive and finite
  kTimestamp,    // negative seconds or nanoseconds >= 1e9
  kOrientation,  // IMU quaternion not finite or not normalisable
  kFutureStamp,  // stamped further ahead of this machine's clock than allowed
  kMalformed,    // bytes that do not deserialize (counted by the reader)
  kOversized,    // more bytes than the reader accepts (counted by the reader)
  kCount
};
const char* ToString(BadSample kind);

// Checks 'msg' and on success points 'view' at its pixels (no copy; valid
// while 'msg' lives) and fills 'geometry' from f, t and the principal point
// (cx, cy), which DisparityImage does not carry: negative values mean the
// image centre. NaN/Inf pixels are not an error: the pipeline treats them
// as no match.
BadSample ViewDisparity(const stereo_msgs::msg::dds_::DisparityImage_& msg, double cx_px,
                        double cy_px, cv::Mat& view, geometry::StereoIntrinsics& geometry,
                        const FrameLimits& limits = FrameLimits());

// stereo_msgs/DisparityImage: a pixel below min_disparity is invalid, whatever
// its value (stereo_image_proc writes min_disparity - 1, which can be
// positive). The pipeline takes every positive finite value as a match, so
// pixels below min_disparity are set to 0 (no match) in 'view', which must
// be writable (the node's own copy of the sample); min_disparity itself is
// valid. Skipped when nothing below min could be counted: min_disparity not
// finite or not above 'lowest_counted_px' (LowestCountedDisparityPx), which
// is at least 0 (everything <= 0 is no match already). Returns true when the
// pass ran.
bool DropBelowMinDisparity(float min_disparity, double lowest_counted_px, cv::Mat& view);

// Roll and pitch of an Imu orientation (yaw ignored).
BadSample TiltFromImu(const sensor_msgs::msg::dds_::Imu_& msg, geometry::RollPitch& tilt);

// The roll rate [rad/s] of an Imu: angular_velocity.x, the body rate about
// x, which for an orientation of roll and pitch with yaw fixed is the roll
// rate. False when the message has none (angular_velocity_covariance[0] =
// -1, the sensor_msgs convention) or it is not finite.
bool RollRateFromImu(const sensor_msgs::msg::dds_::Imu_& msg, double& roll_rate_radps);

// Seconds of a header stamp; kTimestamp when it is not a valid time.
template <typename Time>
BadSample StampSeconds(const Time& stamp, double& seconds) {
  if (stamp.sec() < 0 || stamp.nanosec() >= 1000000000u) return BadSample::kTimestamp;
  seconds = stamp.sec() + stamp.nanosec() * 1e-9;
  return BadSample::kNone;
}

// Seconds of a header stamp that is a valid time at most 'max_ahead_s'
// after 'now_s' (this machine's clock): a sample from the future would make
// every later real one look as if time went back.
template <typename Time>
BadSample StampNotAhead(const Time& stamp, double now_s, double max_ahead_s, double& seconds) {
  if (StampSeconds(stamp, seconds) != BadSample::kNone) return BadSample::kTimestamp;
  return seconds - now_s > max_ahead_s ? BadSample::kFutureStamp : BadSample::kNone;
}

// Confirmed tracks as xhmap_msgs/ObstacleArray (tentative ones are left
// out: the message has no flag for them). Positions are on the floor plane
// (z = 0); covariances fill the x-y block of the 3x3 arrays and mark z with
// -1 as unknown; size is (depth along x, width along y, 0 unknown height).
void ToObstacleArrayMessage(const std::vector<tracking::TrackedObstacle>& tracks,
                            const std_msgs::msg::dds_::Header_& header,
                            xhmap_msgs::msg::dds_::ObstacleArray_& out);

// A CV_8UC1 picture as sensor_msgs/Image mono8, rows packed (step = width);
// reuses the message's buffer. Throws std::invalid_argument for another type.
void ToMonoImageMessage(const cv::Mat& mono8, const std_msgs::msg::dds_::Header_& header,
                        sensor_msgs::msg::dds_::Image_& out);

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_OBSTACLE_CONVERSIONS_H_
