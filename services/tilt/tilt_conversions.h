#ifndef XHMAP_TILT_TILT_CONVERSIONS_H_
#define XHMAP_TILT_TILT_CONVERSIONS_H_

#include <string>

#include "ImuPubSubTypes.h"
#include "TFMessagePubSubTypes.h"
#include "services/tilt/core/tilt_options.h"
#include "services/tilt/core/tilt_sample.h"

namespace xhmap::tilt {

// [rad^2] reported for yaw, which a tilt sensor cannot observe.
constexpr double kUnknownYawVariance = 1e6;

// Fills a sensor_msgs/Imu from a filtered sample: orientation from roll and
// pitch with yaw 0, their variances on the covariance diagonal (yaw
// unknown), the angular velocity of the roll and pitch rates when the
// sample has them (its covariance 0: not estimated), else none (covariance[0]
// = -1, as sensor_msgs says for a missing field), linear acceleration when
// the sample has one (else its covariance[0] = -1 too).
void ToImuMessage(const TiltSample& sample, double stamp_s, const std::string& frame_id,
                  sensor_msgs::msg::dds_::Imu_& out);

// The IMU's static transform for rt/tf_static: base_frame -> frame_id at
// position_m, no rotation, stamped stamp_s [s since the epoch].
void ToImuTransformMessage(const TiltOptions& options, double stamp_s,
                           tf2_msgs::msg::dds_::TFMessage_& out);

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_TILT_CONVERSIONS_H_
