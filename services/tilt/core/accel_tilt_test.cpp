#include "services/tilt/core/accel_tilt.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "services/common/geometry/angles.h"

namespace xhmap::tilt {
namespace {

constexpr double kPrecision = 1e-12;
constexpr double kPi = geometry::kPi;
constexpr double kDeg = geometry::kRadPerDeg;
constexpr double kG = kStandardGravity_mps2;

geometry::RollPitch FromAccel(const Eigen::Vector3d& a) {
  geometry::RollPitch rp;
  EXPECT_EQ(RollPitchFromAccel(a, &rp), SampleStatus::kOk);
  return rp;
}

// The specific force a level accelerometer reads after the body is turned
// by 'rotation' (body to world): R^T (0, 0, g).
Eigen::Vector3d RestingAccel(const Eigen::Matrix3d& rotation) {
  return rotation.transpose() * Eigen::Vector3d(0.0, 0.0, kG);
}

TEST(AccelTiltTest, LevelGivesZero) {
  const geometry::RollPitch rp = FromAccel({0.0, 0.0, kG});
  EXPECT_NEAR(rp.roll_rad, 0.0, kPrecision);
  EXPECT_NEAR(rp.pitch_rad, 0.0, kPrecision);
}

TEST(AccelTiltTest, NoseDownIsPositivePitch) {
  // Turning right-handed about y by +10 deg lowers the nose: body x points
  // forward and down in the world.
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(10.0 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT((r * Eigen::Vector3d::UnitX()).z(), 0.0);
  const Eigen::Vector3d a = RestingAccel(r);
  EXPECT_LT(a.x(), 0.0);  // "up" leans toward the tail
  EXPECT_NEAR(a.x(), -kG * std::sin(10.0 * kDeg), kPrecision);
  const geometry::RollPitch rp = FromAccel(a);
  EXPECT_NEAR(rp.pitch_rad, 10.0 * kDeg, kPrecision);
  EXPECT_NEAR(rp.roll_rad, 0.0, kPrecision);
}

TEST(AccelTiltTest, LeftSideUpIsPositiveRoll) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(15.0 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_GT((r * Eigen::Vector3d::UnitY()).z(), 0.0);  // body y (left) now points up
  const Eigen::Vector3d a = RestingAccel(r);
  EXPECT_GT(a.y(), 0.0);
  const geometry::RollPitch rp = FromAccel(a);
  EXPECT_NEAR(rp.roll_rad, 15.0 * kDeg, kPrecision);
  EXPECT_NEAR(rp.pitch_rad, 0.0, kPrecision);
}

TEST(AccelTiltTest, AccelFormulaMatchesRotation) {
  for (double roll : {-170.0, -45.0, 0.0, 30.0, 120.0}) {
    for (double pitch : {-80.0, -20.0, 0.0, 35.0, 85.0}) {
      const Eigen::Matrix3d r = geometry::RotationFromRollPitchYaw(roll * kDeg, pitch * kDeg, 0.0);
      const Eigen::Vector3d expected = RestingAccel(r);
      const Eigen::Vector3d a = AccelFromRollPitch(roll * kDeg, pitch * kDeg);
      EXPECT_NEAR((a - expected).norm(), 0.0, 1e-12 * kG) << roll << " " << pitch;
      const geometry::RollPitch rp = FromAccel(a);
      EXPECT_NEAR(rp.roll_rad, roll * kDeg, kPrecision);
      EXPECT_NEAR(rp.pitch_rad, pitch * kDeg, kPrecision);
    }
  }
}

TEST(AccelTiltTest, UpsideDownRollIsPi) {
  const geometry::RollPitch rp = FromAccel({0.0, 0.0, -kG});
  EXPECT_NEAR(rp.roll_rad, kPi, kPrecision);  // (-pi, pi]: never -pi
  EXPECT_NEAR(rp.pitch_rad, 0.0, kPrecision);
}

TEST(AccelTiltTest, ScaleOfAccelDoesNotMatter) {
  const Eigen::Vector3d a = AccelFromRollPitch(0.3, -0.2);
  const geometry::RollPitch a1 = FromAccel(a);
  const geometry::RollPitch a2 = FromAccel(0.25 * a);
  EXPECT_NEAR(a1.roll_rad, a2.roll_rad, kPrecision);
  EXPECT_NEAR(a1.pitch_rad, a2.pitch_rad, kPrecision);
}

TEST(AccelTiltTest, BadAccelIsRefused) {
  geometry::RollPitch rp{1.0, 2.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(RollPitchFromAccel({nan, 0.0, kG}, &rp), SampleStatus::kNonFinite);
  EXPECT_EQ(RollPitchFromAccel({0.0, std::numeric_limits<double>::infinity(), 0.0}, &rp),
            SampleStatus::kNonFinite);
  EXPECT_EQ(RollPitchFromAccel({0.0, 0.0, 0.0}, &rp), SampleStatus::kDegenerate);
  EXPECT_EQ(RollPitchFromAccel({0.05, 0.0, 0.05}, &rp), SampleStatus::kDegenerate);
  EXPECT_EQ(rp.roll_rad, 1.0);  // untouched
  EXPECT_EQ(rp.pitch_rad, 2.0);
}

}  // namespace
}  // namespace xhmap::tilt
