#include "services/obstacle/xh/roll_compensation.h"
#include "services/common/geometry/angles.h"

#include <cmath>

#include <gtest/gtest.h>

namespace xhmap::xh {
namespace {

constexpr double kPrecision = 1e-9;

TEST(RollCompensationTest, AngleIsMeasuredMinusCalibrated) {
  const ImageRotation r = RollCompensation(0.3, 0.1, 10.0, 5.0);
  EXPECT_NEAR(r.angle_rad, 0.2, kPrecision);
  EXPECT_NEAR(r.cos_a, std::cos(0.2), kPrecision);
  EXPECT_NEAR(r.sin_a, std::sin(0.2), kPrecision);
}

TEST(RollCompensationTest, ForwardAndInverseUndoEachOther) {
  const ImageRotation r = RollCompensation(0.25, 0.0, 319.5, 239.5);
  double u = 0.0, v = 0.0, back_u = 0.0, back_v = 0.0;
  r.Forward(17.0, 400.0, u, v);
  r.Inverse(u, v, back_u, back_v);
  EXPECT_NEAR(back_u, 17.0, kPrecision);
  EXPECT_NEAR(back_v, 400.0, kPrecision);
  // The principal point stays put.
  r.Forward(319.5, 239.5, u, v);
  EXPECT_NEAR(u, 319.5, kPrecision);
  EXPECT_NEAR(v, 239.5, kPrecision);
}

TEST(RollCompensationTest, PositiveRollTurnsAPointRightOfCentreDown) {
  // A camera rolled left side up sees the floor rise to the right; the
  // compensation moves a point right of the centre down (larger v).
  const ImageRotation r = RollCompensation(0.1, 0.0, 0.0, 0.0);
  double u = 0.0, v = 0.0;
  r.Forward(100.0, 0.0, u, v);
  EXPECT_NEAR(u, 100.0 * std::cos(0.1), kPrecision);
  EXPECT_NEAR(v, 100.0 * std::sin(0.1), kPrecision);
}

TEST(RollCompensationTest, IdentityWhenEveryShiftIsBelowHalfAPixel) {
  // 640x480 about the centre: farthest corner at 399.5 px.
  const double limit = 2.0 * std::asin(0.25 / std::hypot(319.5, 239.5));
  EXPECT_TRUE(IsIdentity(RollCompensation(0.99 * limit, 0.0, 319.5, 239.5), 640, 480));
  EXPECT_FALSE(IsIdentity(RollCompensation(1.01 * limit, 0.0, 319.5, 239.5), 640, 480));
  EXPECT_TRUE(IsIdentity(RollCompensation(0.2, 0.2, 319.5, 239.5), 640, 480));
}

TEST(RollCompensationTest, NearestNeighbourSamplesWithoutInterpolation) {
  // 5x5 image, value = 10 * row + column + 1, rotated by 90 degrees about
  // the centre: dst(u, v) = src(Inverse(u, v)) = src(2 + (v - 2), 2 - (u - 2)).
  cv::Mat src(5, 5, CV_32FC1);
  for (int v = 0; v < 5; ++v) {
    for (int u = 0; u < 5; ++u) src.at<float>(v, u) = 10.0f * v + u + 1.0f;
  }
  const ImageRotation r = RollCompensation(geometry::kPi / 2.0, 0.0, 2.0, 2.0);
  cv::Mat dst;
  CompensateRoll(src, r, dst);
  for (int v = 0; v < 5; ++v) {
    for (int u = 0; u < 5; ++u) {
      EXPECT_EQ(dst.at<float>(v, u), src.at<float>(4 - u, v)) << u << "," << v;
    }
  }
  // A small rotation moves the far corner by one pixel and fills the
  // uncovered border with 0; values are copied, never blended.
  cv::Mat small;
  CompensateRoll(src, RollCompensation(0.3, 0.0, 2.0, 2.0), small);
  for (int v = 0; v < 5; ++v) {
    for (int u = 0; u < 5; ++u) {
      const float x = small.at<float>(v, u);
      EXPECT_EQ(x, std::round(x)) << u << "," << v;
    }
  }
  double us = 0.0, vs = 0.0;
  r.Inverse(0.0, 0.0, us, vs);
  EXPECT_NEAR(us, 0.0, kPrecision);
  EXPECT_NEAR(vs, 4.0, kPrecision);
}

TEST(RollCompensationTest, BytesKeepTheirType) {
  cv::Mat src(3, 4, CV_8UC1, cv::Scalar(7));
  cv::Mat dst;
  CompensateRoll(src, RollCompensation(0.0, 0.0, 1.5, 1.0), dst);
  EXPECT_EQ(dst.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(dst != src), 0);
}

}  // namespace
}  // namespace xhmap::xh
