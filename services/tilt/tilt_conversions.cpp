#include "services/tilt/tilt_conversions.h"

#include <cmath>

#include "services/common/service/diagnostics.h"
#include "services/common/service/transforms.h"
#include "services/tilt/core/accel_tilt.h"

namespace xhmap::tilt {

void ToImuMessage(const TiltSample& sample, double stamp_s, const std::string& frame_id,
                  sensor_msgs::msg::dds_::Imu_& out) {
  service::SetStamp(out.header().stamp(), stamp_s);
  out.header().frame_id(frame_id);
  const Eigen::Quaterniond q =
      geometry::OrientationFromRollPitch(sample.roll_rad, sample.pitch_rad);
  out.orientation().x(q.x());
  out.orientation().y(q.y());
  out.orientation().z(q.z());
  out.orientation().w(q.w());
  out.orientation_covariance().fill(0.0);
  out.orientation_covariance()[0] = sample.roll_var_rad2;
  out.orientation_covariance()[4] = sample.pitch_var_rad2;
  out.orientation_covariance()[8] = kUnknownYawVariance;

  out.angular_velocity_covariance().fill(0.0);
  if (sample.has_rates) {
    // The body rates of orientation Rz(0) Ry(pitch) Rx(roll) turning at
    // (roll rate, pitch rate, yaw rate 0): x is the roll rate itself.
    const double c = std::cos(sample.roll_rad), s = std::sin(sample.roll_rad);
    out.angular_velocity().x(sample.roll_rate_radps);
    out.angular_velocity().y(c * sample.pitch_rate_radps);
    out.angular_velocity().z(-s * sample.pitch_rate_radps);
  } else {
    out.angular_velocity().x(0.0);
    out.angular_velocity().y(0.0);
    out.angular_velocity().z(0.0);
    out.angular_velocity_covariance()[0] = -1.0;
  }

  out.linear_acceleration_covariance().fill(0.0);
  if (sample.has_accel) {
    out.linear_acceleration().x(sample.accel_mps2.x());
    out.linear_acceleration().y(sample.accel_mps2.y());
    out.linear_acceleration().z(sample.accel_mps2.z());
  } else {
    out.linear_acceleration().x(0.0);
    out.linear_acceleration().y(0.0);
    out.linear_acceleration().z(0.0);
    out.linear_acceleration_covariance()[0] = -1.0;
  }
}

void ToImuTransformMessage(const TiltOptions& options, double stamp_s,
                           tf2_msgs::msg::dds_::TFMessage_& out) {
  geometry::RigidTransform t;
  t.translation_m = options.position_m;
  out.transforms().resize(1);
  service::FillTransform(options.base_frame, options.frame_id, t, stamp_s, out.transforms()[0]);
}

}  // namespace xhmap::tilt
