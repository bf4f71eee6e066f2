#include "services/tilt/tilt_conversions.h"

#include <cmath>

#include <gtest/gtest.h>

#include "services/tilt/core/accel_tilt.h"

namespace xhmap::tilt {
namespace {

constexpr double kPrecision = 1e-12;

TEST(TiltConversionsTest, ImuTransformIsAPositionInTheBaseFrame) {
  TiltOptions options;
  options.frame_id = "imu";
  options.base_frame = "chassis";
  options.position_m = Eigen::Vector3d(0.1, -0.2, 0.3);
  tf2_msgs::msg::dds_::TFMessage_ message;
  ToImuTransformMessage(options, 12.5, message);
  ASSERT_EQ(message.transforms().size(), 1u);
  const auto& t = message.transforms()[0];
  EXPECT_EQ(t.header().frame_id(), "chassis");
  EXPECT_EQ(t.child_frame_id(), "imu");
  EXPECT_EQ(t.header().stamp().sec(), 12);
  EXPECT_EQ(t.header().stamp().nanosec(), 500000000u);
  EXPECT_NEAR(t.transform().translation().x(), 0.1, kPrecision);
  EXPECT_NEAR(t.transform().translation().y(), -0.2, kPrecision);
  EXPECT_NEAR(t.transform().translation().z(), 0.3, kPrecision);
  // The readings are already in the base frame's axes: no rotation.
  EXPECT_NEAR(t.transform().rotation().w(), 1.0, kPrecision);
  EXPECT_NEAR(t.transform().rotation().x(), 0.0, kPrecision);
  EXPECT_NEAR(t.transform().rotation().y(), 0.0, kPrecision);
  EXPECT_NEAR(t.transform().rotation().z(), 0.0, kPrecision);
}

TEST(TiltConversionsTest, RoundTripsRollPitchThroughImu) {
  TiltSample s;
  s.roll_rad = 0.2;
  s.pitch_rad = -0.1;
  s.roll_var_rad2 = 1e-4;
  s.pitch_var_rad2 = 2e-4;
  sensor_msgs::msg::dds_::Imu_ imu;
  ToImuMessage(s, 12.25, "base_link", imu);
  EXPECT_EQ(imu.header().stamp().sec(), 12);
  EXPECT_EQ(imu.header().stamp().nanosec(), 250000000u);
  EXPECT_EQ(imu.header().frame_id(), "base_link");
  const Eigen::Quaterniond q(imu.orientation().w(), imu.orientation().x(), imu.orientation().y(),
                             imu.orientation().z());
  geometry::RollPitch rp;
  ASSERT_EQ(geometry::RollPitchFromOrientation(q, &rp), geometry::OrientationStatus::kOk);
  EXPECT_NEAR(rp.roll_rad, 0.2, kPrecision);
  EXPECT_NEAR(rp.pitch_rad, -0.1, kPrecision);
  EXPECT_EQ(imu.orientation_covariance()[0], 1e-4);
  EXPECT_EQ(imu.orientation_covariance()[4], 2e-4);
  EXPECT_EQ(imu.orientation_covariance()[8], kUnknownYawVariance);
  EXPECT_EQ(imu.angular_velocity_covariance()[0], -1.0);
  EXPECT_EQ(imu.linear_acceleration_covariance()[0], -1.0);  // no accel in the sample
}

TEST(TiltConversionsTest, CarriesAcceleration) {
  TiltSample s;
  s.has_accel = true;
  s.accel_mps2 = Eigen::Vector3d(0.1, -0.2, 9.8);
  sensor_msgs::msg::dds_::Imu_ imu;
  ToImuMessage(s, 0.0, "base_link", imu);
  EXPECT_EQ(imu.linear_acceleration().x(), 0.1);
  EXPECT_EQ(imu.linear_acceleration().y(), -0.2);
  EXPECT_EQ(imu.linear_acceleration().z(), 9.8);
  EXPECT_EQ(imu.linear_acceleration_covariance()[0], 0.0);
}

// With rates, angular_velocity is the body rate of the orientation: x the
// roll rate, (y, z) the pitch rate about the rolled y axis.
TEST(TiltConversionsTest, CarriesRatesAsAngularVelocity) {
  TiltSample s;
  s.roll_rad = 0.3;
  s.pitch_rad = 0.1;
  s.roll_rate_radps = 0.5;
  s.pitch_rate_radps = -0.2;
  s.has_rates = true;
  sensor_msgs::msg::dds_::Imu_ imu;
  ToImuMessage(s, 0.0, "base_link", imu);
  EXPECT_EQ(imu.angular_velocity_covariance()[0], 0.0);
  EXPECT_NEAR(imu.angular_velocity().x(), 0.5, kPrecision);
  EXPECT_NEAR(imu.angular_velocity().y(), -0.2 * std::cos(0.3), kPrecision);
  EXPECT_NEAR(imu.angular_velocity().z(), 0.2 * std::sin(0.3), kPrecision);
  // The same from the orientation's derivative: q(t + h) = q(t) * exp(w h / 2).
  const double h = 1e-6;
  const Eigen::Quaterniond q0 = geometry::OrientationFromRollPitch(0.3, 0.1);
  const Eigen::Quaterniond q1 = geometry::OrientationFromRollPitch(0.3 + 0.5 * h, 0.1 - 0.2 * h);
  const Eigen::Quaterniond dq = q0.conjugate() * q1;
  EXPECT_NEAR(2.0 * dq.x() / h, imu.angular_velocity().x(), 1e-5);
  EXPECT_NEAR(2.0 * dq.y() / h, imu.angular_velocity().y(), 1e-5);
  EXPECT_NEAR(2.0 * dq.z() / h, imu.angular_velocity().z(), 1e-5);
}

}  // namespace
}  // namespace xhmap::tilt
