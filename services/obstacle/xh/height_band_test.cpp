#include "services/obstacle/xh/height_band.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace xhmap::xh {
namespace {

constexpr double kPrecision = 1e-9;

geometry::StereoIntrinsics Geometry() {
  return geometry::StereoIntrinsics{500.0, 0.1, 320.0, 240.0};
}

HeightBandOptions Band(double lo, double hi) {
  HeightBandOptions o;
  o.top_fraction = 0.0;
  o.metric_enabled = true;
  o.min_height_m = lo;
  o.max_height_m = hi;
  return o;
}

TEST(HeightBandTest, HeightAboveFloorByHand) {
  const geometry::StereoIntrinsics g = Geometry();
  // Level camera at 1 m: Z = fB / d = 50 / d; height = 1 - (v - cy) Z / f.
  EXPECT_NEAR(HeightAboveFloor(g, 1.0, 0.0, 240.0, 10.0), 1.0, kPrecision);  // optical axis
  EXPECT_NEAR(HeightAboveFloor(g, 1.0, 0.0, 340.0, 10.0), 0.0, kPrecision);  // Z = 5, 1 m below
  EXPECT_NEAR(HeightAboveFloor(g, 1.0, 0.0, 140.0, 25.0), 1.4, kPrecision);  // Z = 2, 0.4 m above
  // Pitched 0.2 rad nose down: the axis point at Z = 5 is 5 sin(0.2) below the camera.
  EXPECT_NEAR(HeightAboveFloor(g, 1.0, 0.2, 240.0, 10.0), 1.0 - 5.0 * std::sin(0.2), kPrecision);
}

TEST(HeightBandTest, FirstUsedRowRounds) {
  EXPECT_EQ(FirstUsedRow(1.0 / 3.0, 480), 160);
  EXPECT_EQ(FirstUsedRow(0.0, 480), 0);
  EXPECT_EQ(FirstUsedRow(0.5, 5), 3);  // 2.5 rounds away from zero
}

TEST(HeightBandTest, IntervalMatchesHeightsAtItsEnds) {
  const geometry::StereoIntrinsics g = Geometry();
  const double h = 0.6;
  for (const double pitch : {0.0, 0.1, -0.05}) {
    const MetricBand m = MakeMetricBand(Band(0.1, 0.5), g, h, pitch);
    for (const double v : {300.0, 400.0, 479.0}) {
      const DisparityInterval i = MetricBandInterval(m, v);
      ASSERT_FALSE(i.empty()) << v;
      EXPECT_NEAR(HeightAboveFloor(g, h, pitch, v, i.lo), 0.1, 1e-9);
      if (std::isfinite(i.hi)) {
        EXPECT_NEAR(HeightAboveFloor(g, h, pitch, v, i.hi), 0.5, 1e-9);
      }
      const double mid = 0.5 * (i.lo + (std::isfinite(i.hi) ? i.hi : 2.0 * i.lo));
      const double height = HeightAboveFloor(g, h, pitch, v, mid);
      EXPECT_GT(height, 0.1);
      EXPECT_LT(height, 0.5);
    }
  }
}

TEST(HeightBandTest, RowsAboveTheHorizonAndAtIt) {
  const geometry::StereoIntrinsics g = Geometry();
  // Level camera at 0.6 m keeping 0.1..2.0 m: at row 140 (above the axis)
  // heights exceed 0.6, limited by 2.0 m: s = 0.1 (140 - 240) = -10,
  // 0.6 - (-10) / d <= 2.0 <=> d >= 10 / 1.4.
  const MetricBand m = MakeMetricBand(Band(0.1, 2.0), g, 0.6, 0.0);
  const DisparityInterval above = MetricBandInterval(m, 140.0);
  EXPECT_NEAR(above.lo, 10.0 / 1.4, kPrecision);
  EXPECT_TRUE(std::isinf(above.hi));
  // On the axis every point is at camera height, inside the band.
  const DisparityInterval axis = MetricBandInterval(m, 240.0);
  EXPECT_TRUE(axis.Contains(1.0));
  EXPECT_TRUE(axis.Contains(100.0));
  // A band entirely above the camera refuses rows below the axis.
  const MetricBand high = MakeMetricBand(Band(0.8, 2.0), g, 0.6, 0.0);
  EXPECT_TRUE(MetricBandInterval(high, 300.0).empty());
  // Disabled: everything.
  HeightBandOptions off = Band(0.1, 2.0);
  off.metric_enabled = false;
  EXPECT_TRUE(MetricBandInterval(MakeMetricBand(off, g, 0.6, 0.0), 300.0).Contains(1e6));
}

TEST(HeightBandTest, ApplyHeightBandZeroesTopRowsAndOutOfBandPixels) {
  const geometry::StereoIntrinsics g = Geometry();
  const MetricBand m = MakeMetricBand(Band(0.1, 0.5), g, 0.6, 0.0);
  // Row 290 (50 below the axis): height = 0.6 - 5 / d. Kept for d in [10, 50].
  cv::Mat src(300, 4, CV_32FC1, cv::Scalar(0.0f));
  src.at<float>(290, 0) = 20.0f;  // 0.35 m: kept
  src.at<float>(290, 1) = 9.0f;   // 0.044 m: below
  src.at<float>(290, 2) = 60.0f;  // 0.517 m: above
  src.at<float>(290, 3) = std::numeric_limits<float>::quiet_NaN();
  src.at<float>(10, 0) = 20.0f;  // in the skipped top rows
  cv::Mat dst, removed;
  ApplyHeightBand(src, 100, m, dst, &removed);
  EXPECT_EQ(dst.at<float>(290, 0), 20.0f);
  EXPECT_EQ(dst.at<float>(290, 1), 0.0f);
  EXPECT_EQ(dst.at<float>(290, 2), 0.0f);
  EXPECT_EQ(dst.at<float>(10, 0), 0.0f);
  EXPECT_EQ(removed.at<std::uint8_t>(290, 1), 255);
  EXPECT_EQ(removed.at<std::uint8_t>(290, 2), 255);
  EXPECT_EQ(removed.at<std::uint8_t>(290, 3), 0);  // no match is not counted
  EXPECT_EQ(removed.at<std::uint8_t>(10, 0), 0);   // top rows are skipped, not counted
}

TEST(HeightBandTest, ValidationRefusesInvertedBand) {
  EXPECT_THROW(ValidateHeightBandOptions(Band(0.5, 0.1)), std::invalid_argument);
  HeightBandOptions o = Band(0.1, 0.5);
  o.top_fraction = 1.0;
  EXPECT_THROW(ValidateHeightBandOptions(o), std::invalid_argument);
  EXPECT_NO_THROW(ValidateHeightBandOptions(Band(0.1, 0.5)));
}

}  // namespace
}  // namespace xhmap::xh
