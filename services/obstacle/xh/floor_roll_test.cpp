#include "services/obstacle/xh/floor_roll.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "services/common/geometry/angles.h"
#include "services/obstacle/xh/demo_camera_testing.h"
#include "services/obstacle/xh/roll_fusion.h"

namespace xhmap::xh {
namespace {

constexpr double kDegree = geometry::kRadPerDeg;
constexpr double kExactTolerance = 0.05 * kDegree;
constexpr double kNoisyTolerance = 0.3 * kDegree;
constexpr int kFirstRow = 120;

// The demo floor (DemoFloorBand, exact) seen by a camera rolled by
// 'roll_rad': the level frame's pixel for (u, v) is Forward of the rolled
// frame's, as the scene library renders it. Noise [px] and dropouts drawn
// from 'seed'.
cv::Mat RolledFloor(double roll_rad, double sigma_px = 0.0, double dropout = 0.0,
                    std::uint64_t seed = 1) {
  const geometry::StereoIntrinsics g = DemoGeometry();
  const FloorBand band = DemoFloorBand();
  const ImageRotation level = RollCompensation(roll_rad, 0.0, g.cx_px, g.cy_px);
  cv::RNG rng(seed);
  cv::Mat f(480, 640, CV_32FC1);
  for (int v = 0; v < f.rows; ++v) {
    for (int u = 0; u < f.cols; ++u) {
      double ul = 0.0, vl = 0.0;
      level.Forward(u, v, ul, vl);
      double d = FloorDisparityAtRow(band, vl);
      d = d > 0.5 ? d + (sigma_px > 0.0 ? rng.gaussian(sigma_px) : 0.0) : 0.0;
      if (dropout > 0.0 && rng.uniform(0.0, 1.0) < dropout) d = 0.0;
      f.at<float>(v, u) = static_cast<float>(d);
    }
  }
  return f;
}

ImageRotation Applied(double angle_rad) {
  const geometry::StereoIntrinsics g = DemoGeometry();
  return RollCompensation(angle_rad, 0.0, g.cx_px, g.cy_px);
}

FloorRollEstimate Estimate(const cv::Mat& frame, double applied_rad,
                           const FloorRollOptions& options = {}) {
  FloorRollEstimator estimator(options);
  return estimator.Estimate(frame, DemoFloorBand(), Applied(applied_rad), kFirstRow);
}

// The camera rolled by r, compensated with r + e: the floor says -e.
TEST(FloorRollTest, RecoversTheResidualOfAnExactFloor) {
  const double roll = 4.0 * kDegree;
  const cv::Mat frame = RolledFloor(roll);
  for (const double e_deg : {-5.0, -3.0, 0.0, 2.0, 5.0}) {
    const FloorRollEstimate e = Estimate(frame, roll + e_deg * kDegree);
    ASSERT_TRUE(e.ok) << e_deg;
    EXPECT_NEAR(e.residual_rad, -e_deg * kDegree, kExactTolerance) << e_deg;
    EXPECT_GT(e.inliers, 1000) << e_deg;
    EXPECT_LT(e.rms_rows, 0.5) << e_deg;
  }
}

// The sign: adding the residual to the applied angle levels the floor, and
// the opposite sign doubles the error.
TEST(FloorRollTest, AddingTheResidualLevelsTheFloor) {
  const double roll = -6.0 * kDegree;
  const cv::Mat frame = RolledFloor(roll);
  const double applied = roll + 3.0 * kDegree;
  const FloorRollEstimate first = Estimate(frame, applied);
  ASSERT_TRUE(first.ok);
  EXPECT_LT(first.residual_rad, 0.0);
  const FloorRollEstimate right = Estimate(frame, applied + first.residual_rad);
  ASSERT_TRUE(right.ok);
  EXPECT_NEAR(right.residual_rad, 0.0, kExactTolerance);
  const FloorRollEstimate wrong = Estimate(frame, applied - first.residual_rad);
  ASSERT_TRUE(wrong.ok);
  EXPECT_NEAR(wrong.residual_rad, 2.0 * first.residual_rad, 2.0 * kExactTolerance);
}

TEST(FloorRollTest, RecoversTheResidualWithNoiseAndDropouts) {
  const double roll = 2.0 * kDegree;
  const cv::Mat frame = RolledFloor(roll, 0.5, 0.1, 11);
  for (const double e_deg : {-5.0, -3.0, 0.0, 2.0, 5.0}) {
    const FloorRollEstimate e = Estimate(frame, roll + e_deg * kDegree);
    ASSERT_TRUE(e.ok) << e_deg << " rms " << e.rms_rows;
    EXPECT_NEAR(e.residual_rad, -e_deg * kDegree, kNoisyTolerance) << e_deg;
  }
}

TEST(FloorRollTest, EightBitFramesGiveTheResidual) {
  const double roll = 3.0 * kDegree;
  const cv::Mat frame = AsDisparityType(RolledFloor(roll), CV_8UC1);
  const FloorRollEstimate e = Estimate(frame, roll - 4.0 * kDegree);
  ASSERT_TRUE(e.ok) << e.rms_rows;
  EXPECT_NEAR(e.residual_rad, 4.0 * kDegree, kNoisyTolerance);
}

TEST(FloorRollTest, SameFrameSameEstimate) {
  const cv::Mat frame = RolledFloor(1.0 * kDegree, 0.5, 0.1, 5);
  FloorRollEstimator estimator;
  const FloorRollEstimate a = estimator.Estimate(frame, DemoFloorBand(), Applied(0.0), kFirstRow);
  const FloorRollEstimate b = estimator.Estimate(frame, DemoFloorBand(), Applied(0.0), kFirstRow);
  EXPECT_EQ(a.residual_rad, b.residual_rad);
  EXPECT_EQ(a.inliers, b.inliers);
}

// A block standing on the floor (DemoBlockFrame) does not pull the fit.
TEST(FloorRollTest, AnObstacleDoesNotMoveTheEstimate) {
  const FloorRollEstimate e = Estimate(DemoBlockFrame(CV_32FC1, 0.2), 0.0);
  ASSERT_TRUE(e.ok);
  EXPECT_NEAR(e.residual_rad, 0.0, 0.1 * kDegree);
}

TEST(FloorRollTest, RefusesWithoutAFloor) {
  const cv::Mat empty = cv::Mat::zeros(480, 640, CV_32FC1);
  const FloorRollEstimate none = Estimate(empty, 0.0);
  EXPECT_FALSE(none.ok);
  EXPECT_EQ(none.candidates, 0);
  // A wall 11 px away fills the view: many samples near the floor line at
  // 11 px, but their disparity does not change with the row.
  const cv::Mat wall(480, 640, CV_32FC1, cv::Scalar(11.0));
  const FloorRollEstimate w = Estimate(wall, 0.0);
  EXPECT_GT(w.candidates, 300);
  EXPECT_FALSE(w.ok);
  // The same wall with the floor before it: the floor (pitch 0.1 rad, as
  // the band) is found level.
  const FloorRollEstimate before = Estimate(DemoFloorFrame(3, CV_32FC1, true), 0.0);
  ASSERT_TRUE(before.ok);
  EXPECT_NEAR(before.residual_rad, 0.0, 0.1 * kDegree);
  // Another type: refused, not thrown.
  EXPECT_FALSE(Estimate(cv::Mat::zeros(480, 640, CV_16UC1), 0.0).ok);
}

// Floor only in a strip of columns: the u' gradient is not measured.
TEST(FloorRollTest, RefusesANarrowFloor) {
  const cv::Mat frame = RolledFloor(0.0);
  const auto strip = [&](int width) {
    cv::Mat f = cv::Mat::zeros(frame.size(), frame.type());
    const cv::Rect r(320 - width / 2, 0, width, frame.rows);
    frame(r).copyTo(f(r));
    return Estimate(f, 0.0);
  };
  // The column spread of a uniform strip is width / sqrt(12); the bound is
  // 640 / 8 = 80 px, a strip of 277 px.
  EXPECT_TRUE(strip(300).ok);
  EXPECT_FALSE(strip(260).ok);
  EXPECT_GT(strip(260).inliers, FloorRollOptions{}.min_inliers);
}

// A plane whose disparity changes with the row at 'factor' times the
// band's rate, crossing the band at row 360: a ramp, or a floor at another
// height. Outside [1/2, 2] times the band's rate it is no floor.
cv::Mat Ramp(double factor) {
  const FloorBand band = DemoFloorBand();
  cv::Mat f(480, 640, CV_32FC1);
  const double d0 = FloorDisparityAtRow(band, 360.0);
  for (int v = 0; v < f.rows; ++v) {
    const double d = d0 + factor * (v - 360.0) / band.increment_rows_per_px;
    f.row(v).setTo(d > 0.5 ? d : 0.0);
  }
  return f;
}

TEST(FloorRollTest, RefusesASlopeUnlikeTheFloor) {
  for (const double factor : {0.55, 1.8}) {
    const FloorRollEstimate e = Estimate(Ramp(factor), 0.0);
    EXPECT_TRUE(e.ok) << factor;
    EXPECT_NEAR(e.residual_rad, 0.0, kExactTolerance) << factor;
  }
  for (const double factor : {0.45, 2.2}) {
    const FloorRollEstimate e = Estimate(Ramp(factor), 0.0);
    EXPECT_FALSE(e.ok) << factor;
    EXPECT_GT(e.inliers, FloorRollOptions{}.min_inliers) << factor;
  }
}

TEST(FloorRollTest, MinInliersIsPinned) {
  const cv::Mat frame = RolledFloor(0.0);
  const FloorRollEstimate e = Estimate(frame, 1.0 * kDegree);
  ASSERT_TRUE(e.ok);
  FloorRollOptions o;
  o.min_inliers = e.inliers;
  EXPECT_TRUE(Estimate(frame, 1.0 * kDegree, o).ok);
  o.min_inliers = e.inliers + 1;
  EXPECT_FALSE(Estimate(frame, 1.0 * kDegree, o).ok);
}

TEST(FloorRollTest, MaxResidualIsPinned) {
  const cv::Mat frame = RolledFloor(0.0);
  FloorRollOptions o;
  o.max_residual_rad = 5.01 * kDegree;
  EXPECT_TRUE(Estimate(frame, 5.0 * kDegree, o).ok);
  o.max_residual_rad = 4.99 * kDegree;
  EXPECT_FALSE(Estimate(frame, 5.0 * kDegree, o).ok);
}

TEST(FloorRollTest, MaxRmsIsPinned) {
  const cv::Mat frame = RolledFloor(0.0, 0.5, 0.0, 9);
  const FloorRollEstimate e = Estimate(frame, 0.0);
  ASSERT_TRUE(e.ok);
  EXPECT_GT(e.rms_rows, 1.0);  // 0.5 px is about 2.5 rows of this floor
  FloorRollOptions o;
  o.max_rms_rows = 1.01 * e.rms_rows;
  EXPECT_TRUE(Estimate(frame, 0.0, o).ok);
  o.max_rms_rows = 0.99 * e.rms_rows;
  EXPECT_FALSE(Estimate(frame, 0.0, o).ok);
}

// The window catches the floor of a 7 deg residual (about 39 rows at the
// edge), and a narrow window loses the edges of it.
TEST(FloorRollTest, TheWindowCatchesSeveralDegrees) {
  const cv::Mat frame = RolledFloor(0.0);
  const FloorRollEstimate wide = Estimate(frame, 7.0 * kDegree);
  ASSERT_TRUE(wide.ok);
  EXPECT_NEAR(wide.residual_rad, -7.0 * kDegree, kExactTolerance);
  FloorRollOptions narrow;
  narrow.window_rows = 10.0;
  EXPECT_LT(Estimate(frame, 7.0 * kDegree, narrow).candidates, wide.candidates / 2);
}

TEST(FloorRollTest, RefusesBadOptions) {
  const auto message = [](FloorRollOptions o) {
    try {
      ValidateFloorRollOptions(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  FloorRollOptions o;
  EXPECT_EQ(message(o), "");
  o.column_step = 0;
  EXPECT_NE(message(o).find("column_step"), std::string::npos);
  o = {};
  o.row_step = 65;
  EXPECT_NE(message(o).find("row_step"), std::string::npos);
  o = {};
  o.window_rows = 0.0;
  EXPECT_NE(message(o).find("window_rows"), std::string::npos);
  o = {};
  o.min_inliers = 2;
  EXPECT_NE(message(o).find("min_inliers"), std::string::npos);
  o = {};
  o.max_rms_rows = std::nan("");
  EXPECT_NE(message(o).find("max_rms_rows"), std::string::npos);
  o = {};
  o.max_residual_rad = 0.5;
  EXPECT_NE(message(o).find("max_residual_rad"), std::string::npos);
  EXPECT_THROW(FloorRollEstimator{o}, std::invalid_argument);
}

TEST(RollFusionTest, AddsTheFloorResidualOnlyWhenOk) {
  FloorRollEstimate floor;
  floor.residual_rad = 0.02;
  floor.ok = true;
  const FusedRoll a = FuseRoll(0.1, floor);
  EXPECT_TRUE(a.from_floor);
  EXPECT_DOUBLE_EQ(a.roll_rad, 0.12);
  EXPECT_DOUBLE_EQ(a.residual_rad, 0.02);
  floor.ok = false;
  const FusedRoll b = FuseRoll(0.1, floor);
  EXPECT_FALSE(b.from_floor);
  EXPECT_DOUBLE_EQ(b.roll_rad, 0.1);
  EXPECT_DOUBLE_EQ(b.residual_rad, 0.0);
}

// Inside the deadband no rotation is applied: the floor's roll is then
// measured from the calibrated roll, not from the IMU's.
TEST(RollFusionTest, InsideTheDeadbandTheResidualIsFromTheCalibratedRoll) {
  const double roll = 2.0 * kDegree;
  const cv::Mat frame = RolledFloor(roll);
  XhStageParams p;
  p.floor = DemoFloorBand();
  p.first_row = kFirstRow;
  p.rotation = Applied(0.5 * kDegree);  // IMU 0.5 deg, calibrated 0
  FloorRollEstimator estimator;
  p.rotate = false;
  const FusedRoll in_band = FuseFloorRoll(estimator, frame, p, 0.5 * kDegree);
  ASSERT_TRUE(in_band.from_floor);
  EXPECT_NEAR(in_band.roll_rad, roll, kExactTolerance);
  EXPECT_NEAR(in_band.residual_rad, roll - 0.5 * kDegree, kExactTolerance);
  p.rotate = true;
  const FusedRoll rotated = FuseFloorRoll(estimator, frame, p, 0.5 * kDegree);
  ASSERT_TRUE(rotated.from_floor);
  EXPECT_NEAR(rotated.roll_rad, roll, kExactTolerance);
  p.floor_enabled = false;
  const FusedRoll no_floor = FuseFloorRoll(estimator, frame, p, 0.5 * kDegree);
  EXPECT_FALSE(no_floor.from_floor);
  EXPECT_DOUBLE_EQ(no_floor.roll_rad, 0.5 * kDegree);
}

}  // namespace
}  // namespace xhmap::xh
