#include "services/obstacle/xh/floor_calibration.h"

#include "services/obstacle/xh/demo_camera_testing.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace xhmap::xh {
namespace {

constexpr double kPrecision = 1e-9;

constexpr double kHeight = 0.6;
constexpr double kPitch = 0.1;

double ExactRow(double d) {
  const geometry::StereoIntrinsics g = DemoGeometry();
  return g.cy_px - g.focal_px * std::tan(kPitch) + d * kHeight / (g.baseline_m * std::cos(kPitch));
}

CalibrationOptions Options() {
  CalibrationOptions o;
  o.min_disparity_px = 9.0;
  o.max_disparity_px = 48.0;
  return o;
}

class FloorCalibratorTest : public ::testing::TestWithParam<int> {};

TEST_P(FloorCalibratorTest, RecoversTheExactFloorLine) {
  const int type = GetParam();
  FloorCalibrator c(Options());
  for (std::uint64_t seed = 1; seed <= 3; ++seed) c.AddFrame(DemoFloorFrame(seed, type));
  const CalibrationResult r = c.Finish(DemoGeometry(), geometry::RollPitch{0.01, kPitch});
  ASSERT_EQ(r.status, CalibrationStatus::kOk) << r.message;
  const FloorCalibration& cal = r.calibration;
  EXPECT_NEAR(cal.band.reference_disparity_px, 9.0, kPrecision);
  EXPECT_NEAR(cal.band.base_row_px, ExactRow(9.0), 0.5);
  EXPECT_NEAR(cal.band.increment_rows_per_px, kHeight / (0.12 * std::cos(kPitch)), 0.03);
  EXPECT_NEAR(FloorRow(cal.band, 45.0), ExactRow(45.0), 0.5);
  // The spread covers the noise: 0.3 px of disparity noise is 1.5 rows
  // (8-bit rounding adds up to 2.5), so +-3 sigma and some margin.
  EXPECT_GT(cal.band.spread_rows, 4.0);
  EXPECT_LT(cal.band.spread_rows, 12.0);
  EXPECT_GT(cal.inlier_fraction, 0.95);
  EXPECT_LT(cal.rms_residual_rows, 0.5);
  EXPECT_GT(cal.floor_pixel_fraction, 0.9);
  EXPECT_EQ(cal.frames, 3);
  EXPECT_EQ(cal.image_width, 640);
  EXPECT_NEAR(cal.roll_rad, 0.01, kPrecision);
  EXPECT_NEAR(cal.pitch_rad, kPitch, kPrecision);
  // Nearly every floor pixel lies within the band.
  const cv::Mat check = DemoFloorFrame(7, type);
  int floor = 0, inside = 0;
  for (int v = 0; v < check.rows; ++v) {
    for (int u = 0; u < check.cols; ++u) {
      const float d = type == CV_8UC1 ? check.at<std::uint8_t>(v, u) : check.at<float>(v, u);
      if (d < 9.0f || d > 48.0f) continue;
      ++floor;
      inside += IsFloorPixel(cal.band, v, d);
    }
  }
  EXPECT_GT(inside, 0.99 * floor);
}

TEST_P(FloorCalibratorTest, AWallDoesNotPullTheFit) {
  FloorCalibrator c(Options());
  c.AddFrame(DemoFloorFrame(3, GetParam(), true));
  const CalibrationResult r = c.Finish(DemoGeometry(), geometry::RollPitch{});
  ASSERT_EQ(r.status, CalibrationStatus::kOk) << r.message;
  EXPECT_NEAR(r.calibration.band.base_row_px, ExactRow(9.0), 1.0);
  EXPECT_NEAR(FloorRow(r.calibration.band, 40.0), ExactRow(40.0), 1.0);
  EXPECT_LT(r.calibration.inlier_levels, r.calibration.levels_used);  // the wall's level was out
}

INSTANTIATE_TEST_SUITE_P(Types, FloorCalibratorTest, ::testing::Values(CV_32FC1, CV_8UC1));

TEST(FloorCalibratorRefusalTest, FramesWithoutFloor) {
  // Nothing matched.
  {
    FloorCalibrator c(Options());
    c.AddFrame(cv::Mat(480, 640, CV_32FC1, cv::Scalar(0.0f)));
    EXPECT_EQ(c.Finish(DemoGeometry(), geometry::RollPitch{}).status, CalibrationStatus::kNoFloor);
  }
  // A wall straight ahead: one disparity everywhere.
  {
    FloorCalibrator c(Options());
    c.AddFrame(cv::Mat(480, 640, CV_32FC1, cv::Scalar(20.0f)));
    const CalibrationResult r = c.Finish(DemoGeometry(), geometry::RollPitch{});
    EXPECT_EQ(r.status, CalibrationStatus::kNoFloor);
    EXPECT_FALSE(r.message.empty());
  }
  // Random disparities.
  {
    cv::Mat noise(480, 640, CV_32FC1);
    cv::RNG rng(5);
    rng.fill(noise, cv::RNG::UNIFORM, 1.0, 60.0);
    FloorCalibrator c(Options());
    c.AddFrame(noise);
    EXPECT_EQ(c.Finish(DemoGeometry(), geometry::RollPitch{}).status, CalibrationStatus::kNoFloor);
  }
  // A ceiling (rows mirrored): slope of the wrong sign.
  {
    cv::Mat ceiling;
    cv::flip(DemoFloorFrame(1, CV_32FC1), ceiling, 0);
    FloorCalibrator c(Options());
    c.AddFrame(ceiling);
    EXPECT_EQ(c.Finish(DemoGeometry(), geometry::RollPitch{}).status, CalibrationStatus::kNoFloor);
  }
  FloorCalibrator none(Options());
  EXPECT_EQ(none.Finish(DemoGeometry(), geometry::RollPitch{}).status,
            CalibrationStatus::kNoFrames);
}

TEST(FloorCalibratorRefusalTest, FramesMustShareTheirSize) {
  FloorCalibrator c(Options());
  c.AddFrame(cv::Mat(48, 64, CV_32FC1, cv::Scalar(0.0f)));
  EXPECT_THROW(c.AddFrame(cv::Mat(48, 65, CV_32FC1, cv::Scalar(0.0f))), std::invalid_argument);
  CalibrationOptions bad = Options();
  bad.max_disparity_px = 5.0;
  EXPECT_THROW(FloorCalibrator{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace xhmap::xh
