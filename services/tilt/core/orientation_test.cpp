#include "services/tilt/core/orientation.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace xhmap::tilt {
namespace {

constexpr double kPrecision = 1e-12;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kG = kStandardGravity_mps2;

RollPitch FromAccel(const Eigen::Vector3d& a) {
  RollPitch rp;
  EXPECT_EQ(RollPitchFromAccel(a, &rp), SampleStatus::kOk);
  return rp;
}

// The specific force a level accelerometer reads after the body is turned
// by 'rotation' (body to world): R^T (0, 0, g).
Eigen::Vector3d RestingAccel(const Eigen::Matrix3d& rotation) {
  return rotation.transpose() * Eigen::Vector3d(0.0, 0.0, kG);
}

TEST(OrientationTest, LevelGivesZero) {
  const RollPitch rp = FromAccel({0.0, 0.0, kG});
  EXPECT_NEAR(rp.roll_rad, 0.0, kPrecision);
  EXPECT_NEAR(rp.pitch_rad, 0.0, kPrecision);
}

TEST(OrientationTest, NoseDownIsPositivePitch) {
  // Turning right-handed about y by +10 deg lowers the nose: body x points
  // forward and down in the world.
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(10.0 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT((r * Eigen::Vector3d::UnitX()).z(), 0.0);
  const Eigen::Vector3d a = RestingAccel(r);
  EXPECT_LT(a.x(), 0.0);  // "up" leans toward the tail
  EXPECT_NEAR(a.x(), -kG * std::sin(10.0 * kDeg), kPrecision);
  const RollPitch rp = FromAccel(a);
  EXPECT_NEAR(rp.pitch_rad, 10.0 * kDeg, kPrecision);
  EXPECT_NEAR(rp.roll_rad, 0.0, kPrecision);
}

TEST(OrientationTest, LeftSideUpIsPositiveRoll) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(15.0 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_GT((r * Eigen::Vector3d::UnitY()).z(), 0.0);  // body y (left) now points up
  const Eigen::Vector3d a = RestingAccel(r);
  EXPECT_GT(a.y(), 0.0);
  const RollPitch rp = FromAccel(a);
  EXPECT_NEAR(rp.roll_rad, 15.0 * kDeg, kPrecision);
  EXPECT_NEAR(rp.pitch_rad, 0.0, kPrecision);
}

TEST(OrientationTest, AccelFormulaMatchesRotation) {
  for (double roll : {-170.0, -45.0, 0.0, 30.0, 120.0}) {
    for (double pitch : {-80.0, -20.0, 0.0, 35.0, 85.0}) {
      const Eigen::Matrix3d r = RotationFromRollPitchYaw(roll * kDeg, pitch * kDeg, 0.0);
      const Eigen::Vector3d expected = RestingAccel(r);
      const Eigen::Vector3d a = AccelFromRollPitch(roll * kDeg, pitch * kDeg);
      EXPECT_NEAR((a - expected).norm(), 0.0, 1e-12 * kG) << roll << " " << pitch;
      const RollPitch rp = FromAccel(a);
      EXPECT_NEAR(rp.roll_rad, roll * kDeg, kPrecision);
      EXPECT_NEAR(rp.pitch_rad, pitch * kDeg, kPrecision);
    }
  }
}

TEST(OrientationTest, UpsideDownRollIsPi) {
  const RollPitch rp = FromAccel({0.0, 0.0, -kG});
  EXPECT_NEAR(rp.roll_rad, kPi, kPrecision);  // (-pi, pi]: never -pi
  EXPECT_NEAR(rp.pitch_rad, 0.0, kPrecision);
}

TEST(OrientationTest, ScaleOfAccelDoesNotMatter) {
  const Eigen::Vector3d a = AccelFromRollPitch(0.3, -0.2);
  const RollPitch a1 = FromAccel(a);
  const RollPitch a2 = FromAccel(0.25 * a);
  EXPECT_NEAR(a1.roll_rad, a2.roll_rad, kPrecision);
  EXPECT_NEAR(a1.pitch_rad, a2.pitch_rad, kPrecision);
}

TEST(OrientationTest, BadAccelIsRefused) {
  RollPitch rp{1.0, 2.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(RollPitchFromAccel({nan, 0.0, kG}, &rp), SampleStatus::kNonFinite);
  EXPECT_EQ(RollPitchFromAccel({0.0, std::numeric_limits<double>::infinity(), 0.0}, &rp),
            SampleStatus::kNonFinite);
  EXPECT_EQ(RollPitchFromAccel({0.0, 0.0, 0.0}, &rp), SampleStatus::kDegenerate);
  EXPECT_EQ(RollPitchFromAccel({0.05, 0.0, 0.05}, &rp), SampleStatus::kDegenerate);
  EXPECT_EQ(rp.roll_rad, 1.0);  // untouched
  EXPECT_EQ(rp.pitch_rad, 2.0);
}

TEST(OrientationTest, QuaternionOfKnownAngles) {
  // Roll 90 deg alone: rotation about x by 90 deg.
  const Eigen::Quaterniond q = OrientationFromRollPitch(kPi / 2.0, 0.0);
  EXPECT_NEAR(q.w(), std::sqrt(0.5), kPrecision);
  EXPECT_NEAR(q.x(), std::sqrt(0.5), kPrecision);
  EXPECT_NEAR(q.y(), 0.0, kPrecision);
  EXPECT_NEAR(q.z(), 0.0, kPrecision);
  // Roll then pitch (fixed axes): q = qy(pitch) * qx(roll), as tf2 setRPY.
  const double r = 0.2, p = -0.3;
  const Eigen::Quaterniond qrp = OrientationFromRollPitch(r, p);
  const double cr = std::cos(r / 2), sr = std::sin(r / 2), cp = std::cos(p / 2),
               sp = std::sin(p / 2);
  EXPECT_NEAR(qrp.w(), cr * cp, kPrecision);
  EXPECT_NEAR(qrp.x(), sr * cp, kPrecision);
  EXPECT_NEAR(qrp.y(), cr * sp, kPrecision);
  EXPECT_NEAR(qrp.z(), -sr * sp, kPrecision);
}

TEST(OrientationTest, QuaternionRoundTrip) {
  for (double roll = -179.0; roll <= 180.0; roll += 17.0) {
    for (double pitch = -89.0; pitch <= 89.0; pitch += 11.0) {
      RollPitch rp;
      ASSERT_EQ(RollPitchFromOrientation(OrientationFromRollPitch(roll * kDeg, pitch * kDeg), &rp),
                SampleStatus::kOk);
      EXPECT_NEAR(rp.roll_rad, roll * kDeg, 1e-10) << roll << " " << pitch;
      EXPECT_NEAR(rp.pitch_rad, pitch * kDeg, 1e-10) << roll << " " << pitch;
    }
  }
}

TEST(OrientationTest, QuaternionYawIsIgnored) {
  const double roll = 0.15, pitch = 0.4;
  const Eigen::Quaterniond q(RotationFromRollPitchYaw(roll, pitch, 2.5));
  RollPitch rp;
  ASSERT_EQ(RollPitchFromOrientation(q, &rp), SampleStatus::kOk);
  EXPECT_NEAR(rp.roll_rad, roll, kPrecision);
  EXPECT_NEAR(rp.pitch_rad, pitch, kPrecision);
}

TEST(OrientationTest, QuaternionIsNormalised) {
  const Eigen::Quaterniond unit = OrientationFromRollPitch(-0.5, 0.25);
  RollPitch rp;
  ASSERT_EQ(RollPitchFromOrientation(Eigen::Quaterniond(unit.coeffs() * 3.0), &rp),
            SampleStatus::kOk);
  EXPECT_NEAR(rp.roll_rad, -0.5, kPrecision);
  EXPECT_NEAR(rp.pitch_rad, 0.25, kPrecision);
  ASSERT_EQ(RollPitchFromOrientation(Eigen::Quaterniond(unit.coeffs() * 1e-4), &rp),
            SampleStatus::kOk);
  EXPECT_NEAR(rp.roll_rad, -0.5, kPrecision);
}

TEST(OrientationTest, BadQuaternionsAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  RollPitch rp{1.0, 2.0};
  EXPECT_EQ(RollPitchFromOrientation(Eigen::Quaterniond(nan, 0, 0, 0), &rp),
            SampleStatus::kNonFinite);
  EXPECT_EQ(RollPitchFromOrientation(Eigen::Quaterniond(1, 0, inf, 0), &rp),
            SampleStatus::kNonFinite);
  EXPECT_EQ(RollPitchFromOrientation(Eigen::Quaterniond(0, 0, 0, 0), &rp),
            SampleStatus::kDegenerate);
  EXPECT_EQ(RollPitchFromOrientation(Eigen::Quaterniond(1e-9, 0, 1e-9, 0), &rp),
            SampleStatus::kDegenerate);
  // Finite entries whose norm overflows.
  EXPECT_EQ(RollPitchFromOrientation(Eigen::Quaterniond(1e300, 1e300, 0, 0), &rp),
            SampleStatus::kNonFinite);
  EXPECT_EQ(rp.roll_rad, 1.0);
  EXPECT_EQ(rp.pitch_rad, 2.0);
}

TEST(OrientationTest, WrapAngle) {
  EXPECT_NEAR(WrapAngle(0.5), 0.5, kPrecision);
  EXPECT_NEAR(WrapAngle(kPi + 0.1), -kPi + 0.1, kPrecision);
  EXPECT_NEAR(WrapAngle(-kPi - 0.1), kPi - 0.1, kPrecision);
  EXPECT_NEAR(WrapAngle(-kPi), kPi, kPrecision);
  EXPECT_NEAR(WrapAngle(7.0 * kPi), kPi, kPrecision);
  EXPECT_NEAR(WrapAngle(4.0 * kPi + 1.0), 1.0, 1e-12);
}

TEST(OrientationTest, RotationFromRollPitchYawIsFixedAxisXyz) {
  // Yaw 90 deg: the frame's x axis points along the reference y axis.
  const Eigen::Matrix3d r = RotationFromRollPitchYaw(0.0, 0.0, kPi / 2.0);
  EXPECT_NEAR((r * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, kPrecision);
  // Roll is applied first: roll 90 then yaw 90 sends y to z, then z stays z.
  const Eigen::Matrix3d ry = RotationFromRollPitchYaw(kPi / 2.0, 0.0, kPi / 2.0);
  EXPECT_NEAR((ry * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 0.0, kPrecision);
}

}  // namespace
}  // namespace xhmap::tilt
