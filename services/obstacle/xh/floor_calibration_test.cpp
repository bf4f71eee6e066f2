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
  const FrameGeometry g = DemoGeometry();
  return g.cy_px - g.focal_px * std::tan(kPitch) + d * kHeight / (g.baseline_m * std::cos(kPitch));
}

// A flat floor (optionally with a wall standing on it), disparity noise and
// dropouts; 8-bit frames are rounded.
cv::Mat FloorFrame(std::uint64_t seed, int type, bool wall = false, double sigma = 0.3) {
  const FrameGeometry g = DemoGeometry();
  cv::RNG rng(seed);
  cv::Mat f(480, 640, CV_32FC1);
  const double wall_d = 11.0;
  for (int v = 0; v < 480; ++v) {
    const double s =
        g.baseline_m * ((v - g.cy_px) * std::cos(kPitch) + g.focal_px * std::sin(kPitch));
    const double floor_d = s / kHeight;
    float* row = f.ptr<float>(v);
    for (int u = 0; u < 640; ++u) {
      double d = floor_d > 0.0 ? floor_d : 0.0;
      if (wall && u < 600 && v >= 50 && floor_d < wall_d) d = wall_d;
      if (d > 0.0) d += rng.gaussian(sigma);
      if (rng.uniform(0.0, 1.0) < 0.05) d = 0.0;
      row[u] = static_cast<float>(d);
    }
  }
  if (type == CV_8UC1) {
    cv::Mat b;
    f.convertTo(b, CV_8U);
    return b;
  }
  return f;
}

CalibrationOptions Options() {
  CalibrationOptions o;
  o.min_disparity_px = 9.0;
  o.max_disparity_px = 48.0;
  return o;
}

TEST(FitFloorLineTest, RecoversTheLineDespiteOutliers) {
  std::vector<LevelPoint> points;
  for (int d = 10; d <= 30; ++d)
    points.push_back({double(d), 100.0 + 5.0 * (d - 10), 100.0, false});
  // A wall: several levels whose peak sits far above the floor row.
  for (int d = 12; d <= 17; ++d) points[d - 10].row_px -= 40.0 + d;
  points.push_back({31.0, 20.0, 100.0, false});
  const LineFit fit = FitFloorLine(points, 10.0, 2.0, 0.1, 100.0);
  ASSERT_TRUE(fit.ok);
  EXPECT_EQ(fit.inliers, 15);
  EXPECT_NEAR(fit.base_row_px, 100.0, kPrecision);
  EXPECT_NEAR(fit.increment_rows_per_px, 5.0, kPrecision);
  EXPECT_NEAR(fit.rms_residual_rows, 0.0, kPrecision);
  EXPECT_FALSE(points[3].inlier);
  EXPECT_TRUE(points[10].inlier);
  EXPECT_FALSE(points.back().inlier);
}

TEST(FitFloorLineTest, RefusesImplausibleSlopes) {
  // A ceiling: rows decrease with disparity.
  std::vector<LevelPoint> points;
  for (int d = 10; d <= 20; ++d) points.push_back({double(d), 300.0 - 4.0 * d, 10.0, false});
  EXPECT_FALSE(FitFloorLine(points, 10.0, 2.0, 0.1, 100.0).ok);
  std::vector<LevelPoint> one = {{10.0, 5.0, 1.0, false}};
  EXPECT_FALSE(FitFloorLine(one, 10.0, 2.0, 0.1, 100.0).ok);
}

class FloorCalibratorTest : public ::testing::TestWithParam<int> {};

TEST_P(FloorCalibratorTest, RecoversTheExactFloorLine) {
  const int type = GetParam();
  FloorCalibrator c(Options());
  for (std::uint64_t seed = 1; seed <= 3; ++seed) c.AddFrame(FloorFrame(seed, type));
  const CalibrationResult r = c.Finish(DemoGeometry(), Tilt{0.01, kPitch});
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
  const cv::Mat check = FloorFrame(7, type);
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
  c.AddFrame(FloorFrame(3, GetParam(), true));
  const CalibrationResult r = c.Finish(DemoGeometry(), Tilt{});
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
    EXPECT_EQ(c.Finish(DemoGeometry(), Tilt{}).status, CalibrationStatus::kNoFloor);
  }
  // A wall straight ahead: one disparity everywhere.
  {
    FloorCalibrator c(Options());
    c.AddFrame(cv::Mat(480, 640, CV_32FC1, cv::Scalar(20.0f)));
    const CalibrationResult r = c.Finish(DemoGeometry(), Tilt{});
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
    EXPECT_EQ(c.Finish(DemoGeometry(), Tilt{}).status, CalibrationStatus::kNoFloor);
  }
  // A ceiling (rows mirrored): slope of the wrong sign.
  {
    cv::Mat ceiling;
    cv::flip(FloorFrame(1, CV_32FC1), ceiling, 0);
    FloorCalibrator c(Options());
    c.AddFrame(ceiling);
    EXPECT_EQ(c.Finish(DemoGeometry(), Tilt{}).status, CalibrationStatus::kNoFloor);
  }
  FloorCalibrator none(Options());
  EXPECT_EQ(none.Finish(DemoGeometry(), Tilt{}).status, CalibrationStatus::kNoFrames);
}

TEST(FloorCalibratorRefusalTest, FramesMustShareTheirSize) {
  FloorCalibrator c(Options());
  c.AddFrame(cv::Mat(48, 64, CV_32FC1, cv::Scalar(0.0f)));
  EXPECT_THROW(c.AddFrame(cv::Mat(48, 65, CV_32FC1, cv::Scalar(0.0f))), std::invalid_argument);
  CalibrationOptions bad = Options();
  bad.max_disparity_px = 5.0;
  EXPECT_THROW(FloorCalibrator{bad}, std::invalid_argument);
}

TEST(OnlineGroundEstimatorTest, FitsEachFrame) {
  OnlineGroundOptions o;
  o.min_disparity_px = 9.0;
  o.max_disparity_px = 40.0;
  o.spread_rows = 7.0;
  OnlineGroundEstimator e(o);
  FloorBand band;
  ASSERT_TRUE(e.Estimate(FloorFrame(2, CV_32FC1), band));
  EXPECT_NEAR(FloorRow(band, 9.0), ExactRow(9.0), 0.7);
  EXPECT_NEAR(FloorRow(band, 40.0), ExactRow(40.0), 0.7);
  EXPECT_NEAR(band.spread_rows, 7.0, kPrecision);
  ASSERT_TRUE(e.Estimate(FloorFrame(3, CV_8UC1), band));
  EXPECT_NEAR(FloorRow(band, 30.0), ExactRow(30.0), 0.7);
  FloorBand untouched = band;
  EXPECT_FALSE(e.Estimate(cv::Mat(480, 640, CV_32FC1, cv::Scalar(20.0f)), untouched));
  EXPECT_NEAR(untouched.base_row_px, band.base_row_px, kPrecision);
}

}  // namespace
}  // namespace xhmap::xh
