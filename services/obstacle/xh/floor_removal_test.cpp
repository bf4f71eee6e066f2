#include "services/obstacle/xh/floor_removal.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "services/obstacle/xh/xh_map_testing.h"

namespace xhmap::xh {
namespace {

constexpr double kPrecision = 1e-9;

// base 100 at d = 10, 5 rows per px, +-8 rows.
FloorBand Band() {
  FloorBand b;
  b.reference_disparity_px = 10.0;
  b.base_row_px = 100.0;
  b.increment_rows_per_px = 5.0;
  b.spread_rows = 8.0;
  return b;
}

// The exact floor line for camera height h, baseline B and pitch theta.
double ExactFloorRow(double d, double f, double cy, double h, double b, double theta) {
  return cy - f * std::tan(theta) + d * h / (b * std::cos(theta));
}

TEST(FloorRemovalTest, LineAndInverse) {
  const FloorBand b = Band();
  EXPECT_NEAR(FloorRow(b, 10.0), 100.0, kPrecision);
  EXPECT_NEAR(FloorRow(b, 14.0), 120.0, kPrecision);
  EXPECT_NEAR(FloorDisparityAtRow(b, 120.0), 14.0, kPrecision);
  // Row 120: floor for |120 - (100 + 5 (d - 10))| <= 8, d in [12.4, 15.6].
  const DisparityInterval i = FloorDisparityInterval(b, 120.0);
  EXPECT_NEAR(i.lo, 12.4, kPrecision);
  EXPECT_NEAR(i.hi, 15.6, kPrecision);
}

TEST(FloorRemovalTest, PixelClassification) {
  const FloorBand b = Band();
  EXPECT_TRUE(IsFloorPixel(b, 120, 14.0f));
  EXPECT_TRUE(IsFloorPixel(b, 120, 12.5f));
  EXPECT_FALSE(IsFloorPixel(b, 120, 12.3f));
  EXPECT_FALSE(IsFloorPixel(b, 120, 15.7f));
  EXPECT_FALSE(IsFloorPixel(b, 120, 0.0f));
  EXPECT_FALSE(IsFloorPixel(b, 120, std::numeric_limits<float>::quiet_NaN()));
  EXPECT_FALSE(IsFloorPixel(b, 120, std::numeric_limits<float>::infinity()));
  // Above the horizon (row 40: floor disparities would be negative).
  EXPECT_FALSE(IsFloorPixel(b, 40, 1.0f));
}

TEST(FloorRemovalTest, ValidationNamesTheProblem) {
  FloorBand b = Band();
  b.increment_rows_per_px = 0.0;
  EXPECT_THROW(ValidateFloorBand(b), std::invalid_argument);
  b = Band();
  b.spread_rows = -1.0;
  EXPECT_THROW(ValidateFloorBand(b), std::invalid_argument);
  EXPECT_NO_THROW(ValidateFloorBand(Band()));
}

TEST(FloorRemovalTest, PitchMovesTheBandLikeTheExactLine) {
  const double f = 486.0, cy = 239.5, h = 0.6, baseline = 0.12;
  const double calibration_pitch = 0.1;
  FloorBand cal;
  cal.reference_disparity_px = 9.0;
  cal.base_row_px = ExactFloorRow(9.0, f, cy, h, baseline, calibration_pitch);
  cal.increment_rows_per_px = h / (baseline * std::cos(calibration_pitch));
  cal.spread_rows = 5.0;
  for (const double pitch : {0.1, 0.0, 0.187, 0.013, -0.05}) {
    const FloorBand moved = FloorBandAtPitch(cal, calibration_pitch, pitch, f);
    for (const double d : {9.0, 20.0, 40.0}) {
      EXPECT_NEAR(FloorRow(moved, d), ExactFloorRow(d, f, cy, h, baseline, pitch), 1e-9)
          << "pitch " << pitch << " d " << d;
    }
    EXPECT_NEAR(moved.spread_rows, 5.0, kPrecision);
  }
  // Nose down by delta moves the floor up the image by about f tan(delta).
  const FloorBand down = FloorBandAtPitch(cal, calibration_pitch, calibration_pitch + 0.02, f);
  EXPECT_NEAR(FloorRow(down, 9.0) - FloorRow(cal, 9.0), -f * std::tan(0.02), 0.1);
}

TEST(FloorRemovalTest, RemoveFloorZeroesOnlyFloorPixels) {
  const FloorBand b = Band();
  // Row 120 (floor d in [12.4, 15.6]) and row 60 (none).
  cv::Mat src(121, 4, CV_32FC1, cv::Scalar(0.0f));
  float* r120 = src.ptr<float>(120);
  r120[0] = 14.0f;
  r120[1] = 20.0f;
  r120[2] = 12.5f;
  r120[3] = 0.0f;
  src.at<float>(60, 0) = 14.0f;
  cv::Mat dst, removed;
  RemoveFloor(src, b, dst, &removed);
  EXPECT_EQ(dst.at<float>(120, 0), 0.0f);
  EXPECT_EQ(dst.at<float>(120, 1), 20.0f);
  EXPECT_EQ(dst.at<float>(120, 2), 0.0f);
  EXPECT_EQ(dst.at<float>(60, 0), 14.0f);
  EXPECT_EQ(removed.at<std::uint8_t>(120, 0), 255);
  EXPECT_EQ(removed.at<std::uint8_t>(120, 1), 0);
  EXPECT_EQ(removed.at<std::uint8_t>(120, 3), 0);  // no match is not floor
  EXPECT_EQ(cv::countNonZero(removed), 2);

  cv::Mat bytes(121, 2, CV_8UC1, cv::Scalar(0));
  bytes.at<std::uint8_t>(120, 0) = 13;  // floor
  bytes.at<std::uint8_t>(120, 1) = 16;  // above 15.6
  RemoveFloor(bytes, b, dst);
  EXPECT_EQ(dst.at<std::uint8_t>(120, 0), 0);
  EXPECT_EQ(dst.at<std::uint8_t>(120, 1), 16);
}

TEST(FloorRemovalTest, FloorEvidenceUsesTheBinOfTheRowsFloorLine) {
  FloorBand b = Band();  // row 120 -> floor at d = 14, row 125 -> 15
  XhMap map = testing::MakeXhMap(2, 10.0, 20.0, 4);
  cv::Mat removed(130, 4, CV_8UC1, cv::Scalar(0));
  removed.at<std::uint8_t>(120, 0) = 255;
  removed.at<std::uint8_t>(120, 3) = 255;
  removed.at<std::uint8_t>(125, 1) = 255;
  removed.at<std::uint8_t>(50, 1) = 255;  // floor line at d = -4: counts nowhere
  AccumulateFloorEvidence(removed, b, 0, map);
  const XhMapLayout& l = map.layout;
  EXPECT_EQ(map.floor_counts[l.Index(0, 4)], 1u);  // d = 14 is bin 4
  EXPECT_EQ(map.floor_counts[l.Index(1, 4)], 1u);
  EXPECT_EQ(map.floor_counts[l.Index(0, 5)], 1u);
  std::uint32_t total = 0;
  for (const auto c : map.floor_counts) total += c;
  EXPECT_EQ(total, 3u);
}

}  // namespace
}  // namespace xhmap::xh
