#include "services/common/geometry/orientation.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "services/common/geometry/angles.h"

namespace xhmap::geometry {
namespace {

constexpr double kPrecision = 1e-12;
constexpr double kDeg = kRadPerDeg;

TEST(OrientationTest, QuaternionOfKnownAngles) {
  // Roll 90 deg alone: rotation about x by 90 deg.
  const Eigen::Quaterniond q = geometry::OrientationFromRollPitch(kPi / 2.0, 0.0);
  EXPECT_NEAR(q.w(), std::sqrt(0.5), kPrecision);
  EXPECT_NEAR(q.x(), std::sqrt(0.5), kPrecision);
  EXPECT_NEAR(q.y(), 0.0, kPrecision);
  EXPECT_NEAR(q.z(), 0.0, kPrecision);
  // Roll then pitch (fixed axes): q = qy(pitch) * qx(roll), as tf2 setRPY.
  const double r = 0.2, p = -0.3;
  const Eigen::Quaterniond qrp = geometry::OrientationFromRollPitch(r, p);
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
      geometry::RollPitch rp;
      ASSERT_EQ(geometry::RollPitchFromOrientation(
                    geometry::OrientationFromRollPitch(roll * kDeg, pitch * kDeg), &rp),
                OrientationStatus::kOk);
      EXPECT_NEAR(rp.roll_rad, roll * kDeg, 1e-10) << roll << " " << pitch;
      EXPECT_NEAR(rp.pitch_rad, pitch * kDeg, 1e-10) << roll << " " << pitch;
    }
  }
}

TEST(OrientationTest, QuaternionYawIsIgnored) {
  const double roll = 0.15, pitch = 0.4;
  const Eigen::Quaterniond q(geometry::RotationFromRollPitchYaw(roll, pitch, 2.5));
  geometry::RollPitch rp;
  ASSERT_EQ(geometry::RollPitchFromOrientation(q, &rp), OrientationStatus::kOk);
  EXPECT_NEAR(rp.roll_rad, roll, kPrecision);
  EXPECT_NEAR(rp.pitch_rad, pitch, kPrecision);
}

TEST(OrientationTest, QuaternionIsNormalised) {
  const Eigen::Quaterniond unit = geometry::OrientationFromRollPitch(-0.5, 0.25);
  geometry::RollPitch rp;
  ASSERT_EQ(geometry::RollPitchFromOrientation(Eigen::Quaterniond(unit.coeffs() * 3.0), &rp),
            OrientationStatus::kOk);
  EXPECT_NEAR(rp.roll_rad, -0.5, kPrecision);
  EXPECT_NEAR(rp.pitch_rad, 0.25, kPrecision);
  ASSERT_EQ(geometry::RollPitchFromOrientation(Eigen::Quaterniond(unit.coeffs() * 1e-4), &rp),
            OrientationStatus::kOk);
  EXPECT_NEAR(rp.roll_rad, -0.5, kPrecision);
}

TEST(OrientationTest, BadQuaternionsAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  geometry::RollPitch rp{1.0, 2.0};
  EXPECT_EQ(geometry::RollPitchFromOrientation(Eigen::Quaterniond(nan, 0, 0, 0), &rp),
            OrientationStatus::kNonFinite);
  EXPECT_EQ(geometry::RollPitchFromOrientation(Eigen::Quaterniond(1, 0, inf, 0), &rp),
            OrientationStatus::kNonFinite);
  EXPECT_EQ(geometry::RollPitchFromOrientation(Eigen::Quaterniond(0, 0, 0, 0), &rp),
            OrientationStatus::kDegenerate);
  EXPECT_EQ(geometry::RollPitchFromOrientation(Eigen::Quaterniond(1e-9, 0, 1e-9, 0), &rp),
            OrientationStatus::kDegenerate);
  // Finite entries whose norm overflows.
  EXPECT_EQ(geometry::RollPitchFromOrientation(Eigen::Quaterniond(1e300, 1e300, 0, 0), &rp),
            OrientationStatus::kNonFinite);
  EXPECT_EQ(rp.roll_rad, 1.0);
  EXPECT_EQ(rp.pitch_rad, 2.0);
}

TEST(OrientationTest, WrapAngle) {
  EXPECT_NEAR(geometry::WrapAngle(0.5), 0.5, kPrecision);
  EXPECT_NEAR(geometry::WrapAngle(kPi + 0.1), -kPi + 0.1, kPrecision);
  EXPECT_NEAR(geometry::WrapAngle(-kPi - 0.1), kPi - 0.1, kPrecision);
  EXPECT_NEAR(geometry::WrapAngle(-kPi), kPi, kPrecision);
  EXPECT_NEAR(geometry::WrapAngle(7.0 * kPi), kPi, kPrecision);
  EXPECT_NEAR(geometry::WrapAngle(4.0 * kPi + 1.0), 1.0, 1e-12);
}

TEST(OrientationTest, RotationFromRollPitchYawIsFixedAxisXyz) {
  // Yaw 90 deg: the frame's x axis points along the reference y axis.
  const Eigen::Matrix3d r = geometry::RotationFromRollPitchYaw(0.0, 0.0, kPi / 2.0);
  EXPECT_NEAR((r * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, kPrecision);
  // Roll is applied first: roll 90 then yaw 90 sends y to z, then z stays z.
  const Eigen::Matrix3d ry = geometry::RotationFromRollPitchYaw(kPi / 2.0, 0.0, kPi / 2.0);
  EXPECT_NEAR((ry * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 0.0, kPrecision);
}

TEST(OrientationTest, RollPitchFromUpOfKnownVectors) {
  const RollPitch level = RollPitchFromUp({0.0, 0.0, 2.0});
  EXPECT_NEAR(level.roll_rad, 0.0, kPrecision);
  EXPECT_NEAR(level.pitch_rad, 0.0, kPrecision);
  // Nose down 30 deg: "up" leans toward the tail (negative x).
  const RollPitch nose_down = RollPitchFromUp({-std::sin(30 * kDeg), 0.0, std::cos(30 * kDeg)});
  EXPECT_NEAR(nose_down.pitch_rad, 30 * kDeg, kPrecision);
  EXPECT_NEAR(nose_down.roll_rad, 0.0, kPrecision);
  // Upside down: roll pi, never -pi.
  EXPECT_NEAR(RollPitchFromUp({0.0, -0.0, -1.0}).roll_rad, kPi, kPrecision);
}

// Values the orientation maths gave while it lived in the tilt core, for
// samples of every quadrant: moving it changed no result.
TEST(OrientationTest, SameResultsAsBefore) {
  struct Case {
    double w, x, y, z;
    double roll_rad, pitch_rad;
  };
  const Case cases[] = {
      {1, 0, 0, 0, 0, -0},
      {0.9, 0.1, -0.2, 0.3, 0.070471344578795669, -0.45794442046709455},
      {0.2, 0.7, 0.1, -0.4, 2.5535900500422253, 1.0296968008377512},
      {-0.5, 0.5, 0.5, 0.5, 0, -1.5707963267948966},
      {0.1, -0.3, 0.9, 0.2, 2.8023000391357487, 0.32128858926481035},
      {0, 1, 0, 0, 3.1415926535897931, -0},
      {3, -1, 2, 0.5, -0.75510440347867325, 1.1488185643994167},
      {0.01, 0.02, -0.03, 0.004, 3.0072712116368248, -0.56654867164796441},
  };
  for (const Case& c : cases) {
    RollPitch rp;
    ASSERT_EQ(RollPitchFromOrientation(Eigen::Quaterniond(c.w, c.x, c.y, c.z), &rp),
              OrientationStatus::kOk);
    EXPECT_DOUBLE_EQ(rp.roll_rad, c.roll_rad);
    EXPECT_DOUBLE_EQ(rp.pitch_rad, c.pitch_rad);
  }
}

}  // namespace
}  // namespace xhmap::geometry
