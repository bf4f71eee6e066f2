// Roll the IMU gets wrong: frames of a camera whose roll oscillates, paired
// with an IMU roll that lags, through the XH-map pipeline with and without
// the floor's residual roll; and the floor roll estimator on rendered
// scenes.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_testing.h"
#include "services/common/geometry/angles.h"
#include "services/obstacle/xh/demo_camera_testing.h"
#include "services/obstacle/xh/floor_roll.h"
#include "services/obstacle/xh/pipeline.h"
#include "tests/scene/empty_floor_calibration.h"

namespace xhmap::xh {
namespace {

constexpr double kHeightM = 0.6;
constexpr double kPitch = 0.1;  // [rad] of the calibration and every frame
constexpr double kDegree = geometry::kRadPerDeg;
constexpr double kTwoPi = 6.28318530717958647692;
constexpr double kFalseCellDistanceM = 0.3;  // occupied farther than this from a footprint
constexpr double kFoundDistanceM = 0.15;     // a detection this close to a footprint finds it

using scene::testing::MakeBox;

scene::SceneOptions Scene(double roll_rad, double sigma_px, double dropout) {
  scene::SceneOptions o = scene::testing::DemoCameraScene(kPitch, roll_rad);
  o.noise.disparity_sigma_px = sigma_px;
  o.noise.dropout_fraction = dropout;
  o.noise.seed = 5;
  return o;
}

std::vector<scene::Box> Boxes() {
  return {MakeBox(2.5, 0.6, 0.5, 0.5, 0.7), MakeBox(4.0, -1.0, 0.6, 0.6, 1.0),
          MakeBox(1.8, -0.4, 0.3, 0.3, 0.4)};
}

// The band of the empty floor at the calibration tilt, found by the
// calibrator from four noisy frames.
FloorCalibration Calibrate() {
  return testing::CalibrateEmptyFloor(Scene(0.0, 0.25, 0.05), DemoGeometry(),
                                      geometry::RollPitch{0.0, kPitch});
}

using scene::testing::DistanceToFootprint;

// Occupied cells whose centre is farther than kFalseCellDistanceM from
// every obstacle's footprint.
int FalseCells(const PipelineResult& r, const std::vector<scene::GroundTruthObstacle>& truth) {
  int count = 0;
  for (int row = 0; row < r.grid.height; ++row) {
    for (int col = 0; col < r.grid.width; ++col) {
      if (r.grid.At(col, row) < grid::kOccupancyObstacleMin) continue;
      double x = 0.0, y = 0.0;
      r.grid.CellCentre(col, row, x, y);
      double nearest = 1e9;
      for (const auto& o : truth) nearest = std::min(nearest, DistanceToFootprint(o, x, y));
      count += nearest > kFalseCellDistanceM;
    }
  }
  return count;
}

// Obstacles with a detection within kFoundDistanceM of their footprint.
int Found(const PipelineResult& r, const std::vector<scene::GroundTruthObstacle>& truth) {
  int found = 0;
  for (const auto& o : truth) {
    bool hit = false;
    for (const Detection& d : r.detections)
      hit = hit || DistanceToFootprint(o, d.x_m, d.y_m) <= kFoundDistanceM;
    found += hit;
  }
  return found;
}

// The empty floor's calibration, made once for every test here.
const FloorCalibration& SharedCalibration() {
  static const FloorCalibration calibration = Calibrate();
  return calibration;
}

class FloorRollSceneTest : public ::testing::Test {
 protected:
  static FloorRollEstimate Estimate(const cv::Mat& disparity, double applied_rad) {
    const geometry::StereoIntrinsics g = DemoGeometry();
    FloorRollEstimator estimator;
    return estimator.Estimate(disparity, SharedCalibration().band,
                              RollCompensation(applied_rad, 0.0, g.cx_px, g.cy_px),
                              FirstUsedRow(HeightBandOptions{}.top_fraction, disparity.rows));
  }
};

// Rendered with roll r, compensated with r + e: the floor says -e, with
// boxes in the view, exact and with 0.5 px noise and 10 % dropouts.
TEST_F(FloorRollSceneTest, RecoversTheResidualOfARenderedScene) {
  for (const double roll_deg : {-7.0, 3.0}) {
    for (const bool noisy : {false, true}) {
      scene::SceneOptions o = Scene(roll_deg * kDegree, noisy ? 0.5 : 0.0, noisy ? 0.1 : 0.0);
      o.boxes = Boxes();
      const cv::Mat disparity = scene::Scene(o).Render(0.0).disparity;
      for (const double e_deg : {-5.0, -3.0, 0.0, 2.0, 5.0}) {
        const FloorRollEstimate e = Estimate(disparity, (roll_deg + e_deg) * kDegree);
        ASSERT_TRUE(e.ok) << roll_deg << " " << e_deg << " " << noisy;
        EXPECT_NEAR(e.residual_rad, -e_deg * kDegree, (noisy ? 0.25 : 0.1) * kDegree)
            << "roll " << roll_deg << " deg, error " << e_deg << " deg, noisy " << noisy;
      }
    }
  }
}

// A wall right before the camera fills the view: no floor, no estimate.
TEST_F(FloorRollSceneTest, RefusesWithoutAVisibleFloor) {
  scene::SceneOptions o = Scene(2.0 * kDegree, 0.25, 0.05);
  o.boxes = {MakeBox(1.0, 0.0, 0.5, 10.0, 5.0)};
  const FloorRollEstimate e = Estimate(scene::Scene(o).Render(0.0).disparity, 0.0);
  EXPECT_FALSE(e.ok) << e.inliers << " inliers, rms " << e.rms_rows;
}

// Through the pipeline: without a visible floor the IMU's roll is used as
// it is.
TEST_F(FloorRollSceneTest, WithoutAFloorThePipelineKeepsTheImuRoll) {
  scene::SceneOptions o = Scene(2.0 * kDegree, 0.25, 0.05);
  o.boxes = {MakeBox(1.0, 0.0, 0.5, 10.0, 5.0)};
  PipelineOptions options;
  options.camera_height_m = kHeightM;
  options.calibration = SharedCalibration();
  Pipeline pipeline(options);
  const PipelineResult& r = pipeline.Process(scene::Scene(o).Render(0.0).disparity, DemoGeometry(),
                                             geometry::RollPitch{3.0 * kDegree, kPitch});
  EXPECT_FALSE(r.stats.roll_from_floor);
  EXPECT_EQ(r.stats.roll_residual_rad, 0.0);
  EXPECT_DOUBLE_EQ(r.stats.roll_compensation_rad, 3.0 * kDegree);
}

struct LagCase {
  std::string name;
  double amplitude_deg;
  double frequency_hz;
  double lag_s;  // the IMU's roll is that of this much earlier
};

struct LagFigures {
  int worst_false_cells = 0;  // in one frame
  long total_false_cells = 0;
  int box_frames = 0;    // obstacles in view summed over the frames
  int missed_boxes = 0;  // box-frames without a detection
  int floor_frames = 0;  // frames whose roll came from the floor
  double worst_roll_error_deg = 0.0;
};

constexpr int kFrames = 25;
constexpr double kFramePeriodS = 0.04;

LagFigures RunLag(const LagCase& c, const FloorCalibration& calibration, bool floor_roll) {
  PipelineOptions options;
  options.camera_height_m = kHeightM;
  options.calibration = calibration;
  options.floor_roll.enabled = floor_roll;
  Pipeline pipeline(options);
  LagFigures f;
  const double amplitude = c.amplitude_deg * kDegree;
  const auto roll_at = [&](double t) { return amplitude * std::sin(kTwoPi * c.frequency_hz * t); };
  for (int i = 0; i < kFrames; ++i) {
    const double t = kFramePeriodS * i;
    scene::SceneOptions o = Scene(roll_at(t), 0.25, 0.05);
    o.boxes = Boxes();
    const scene::Frame frame = scene::Scene(o).Render(t);
    const PipelineResult& r = pipeline.Process(frame.disparity, DemoGeometry(),
                                               geometry::RollPitch{roll_at(t - c.lag_s), kPitch});
    const int false_cells = FalseCells(r, frame.obstacles);
    f.worst_false_cells = std::max(f.worst_false_cells, false_cells);
    f.total_false_cells += false_cells;
    f.box_frames += static_cast<int>(frame.obstacles.size());
    f.missed_boxes += static_cast<int>(frame.obstacles.size()) - Found(r, frame.obstacles);
    f.floor_frames += r.stats.roll_from_floor;
    const double used = roll_at(t - c.lag_s) + r.stats.roll_residual_rad;
    f.worst_roll_error_deg =
        std::max(f.worst_roll_error_deg, std::abs(used - roll_at(t)) / kDegree);
  }
  return f;
}

class RollLagSceneTest : public ::testing::TestWithParam<LagCase> {};

// Targets: +-5 deg at 2 Hz with the IMU 50 ms late gives no false cell;
// +-10 deg at 1 Hz 100 ms late at most 0.5 % of the grid; every box is
// found in every frame; with the IMU on time nothing is worse than without
// the floor.
TEST_P(RollLagSceneTest, FloorRollRemovesTheFalseObstacles) {
  const LagCase& c = GetParam();
  const LagFigures off = RunLag(c, SharedCalibration(), false);
  const LagFigures on = RunLag(c, SharedCalibration(), true);
  std::printf(
      "roll lag '%s': false cells (worst frame / all %d frames) floor roll off %d / %ld, on %d / "
      "%ld; boxes found (box-frames) off %d, on %d of %d; roll from the floor in %d frames; "
      "worst roll error off %.2f deg, on %.2f deg\n",
      c.name.c_str(), kFrames, off.worst_false_cells, off.total_false_cells, on.worst_false_cells,
      on.total_false_cells, off.box_frames - off.missed_boxes, on.box_frames - on.missed_boxes,
      on.box_frames, on.floor_frames, off.worst_roll_error_deg, on.worst_roll_error_deg);
  const int grid_cells = GridOptions{}.width_cells * GridOptions{}.height_cells;
  EXPECT_EQ(on.missed_boxes, 0);
  EXPECT_EQ(on.floor_frames, kFrames);
  EXPECT_LE(on.total_false_cells, off.total_false_cells);
  if (c.lag_s == 0.0) {
    EXPECT_LE(on.missed_boxes, off.missed_boxes);
    EXPECT_LE(on.worst_false_cells, off.worst_false_cells);
  } else if (c.amplitude_deg <= 5.0) {
    EXPECT_GT(off.worst_false_cells, 0) << "the lag must matter without the floor";
    EXPECT_EQ(on.worst_false_cells, 0);
  } else {
    EXPECT_GT(off.worst_false_cells, grid_cells / 200) << "the lag must matter without the floor";
    EXPECT_LE(on.worst_false_cells, grid_cells / 200);
  }
}

INSTANTIATE_TEST_SUITE_P(Lags, RollLagSceneTest,
                         ::testing::Values(LagCase{"5deg2Hz50ms", 5.0, 2.0, 0.05},
                                           LagCase{"10deg1Hz100ms", 10.0, 1.0, 0.1},
                                           LagCase{"5deg2Hz0ms", 5.0, 2.0, 0.0},
                                           LagCase{"10deg1Hz0ms", 10.0, 1.0, 0.0}),
                         [](const ::testing::TestParamInfo<LagCase>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace xhmap::xh
