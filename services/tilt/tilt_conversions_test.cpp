#include "services/tilt/tilt_conversions.h"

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

}  // namespace
}  // namespace xhmap::tilt
