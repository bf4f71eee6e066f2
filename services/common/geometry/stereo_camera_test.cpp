#include "services/common/geometry/stereo_camera.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "services/common/geometry/angles.h"

namespace xhmap::geometry {
namespace {

constexpr double kPrecision = 1e-12;

TEST(StereoCameraTest, ThalesBothWays) {
  const StereoIntrinsics c{500.0, 0.1, 320.0, 240.0};
  EXPECT_NEAR(DepthFromDisparity(c, 10.0), 5.0, kPrecision);
  EXPECT_NEAR(DisparityFromDepth(c, 5.0), 10.0, kPrecision);
  EXPECT_NEAR(LateralFromColumn(c, 420.0, 5.0), 1.0, kPrecision);
  EXPECT_NEAR(VerticalFromRow(c, 190.0, 5.0), -0.5, kPrecision);
}

TEST(StereoCameraTest, ACameraIsItsIntrinsics) {
  StereoCamera camera;
  camera.focal_px = 700.0;
  camera.width = 1226;
  const StereoIntrinsics& k = camera;
  EXPECT_EQ(k.focal_px, 700.0);
  EXPECT_NEAR(DepthFromDisparity(camera, 70.0), 700.0 * 0.12 / 70.0, kPrecision);
}

TEST(StereoCameraTest, Validity) {
  EXPECT_TRUE(IsValid(StereoIntrinsics{}));
  EXPECT_FALSE(IsValid(StereoIntrinsics{0.0, 0.12, 319.5, 239.5}));
  EXPECT_FALSE(IsValid(StereoIntrinsics{486.0, -0.12, 319.5, 239.5}));
  EXPECT_FALSE(IsValid(StereoIntrinsics{486.0, 0.12, std::nan(""), 239.5}));
  EXPECT_FALSE(
      IsValid(StereoIntrinsics{486.0, 0.12, 319.5, std::numeric_limits<double>::infinity()}));
}

TEST(AnglesTest, PiAndDegrees) {
  EXPECT_EQ(kPi, std::acos(-1.0));
  EXPECT_EQ(kRadPerDeg, 3.14159265358979323846 / 180.0);
  EXPECT_NEAR(DegreesFromRadians(kPi / 2.0), 90.0, kPrecision);
}

}  // namespace
}  // namespace xhmap::geometry
