// The pipeline on real 8-bit disparity (shared/data/sidewalk): pavement
// with curbs, grass, bushes and trees. The rig's scale is uncertain, so the
// floor is calibrated from the frame itself (with its roll), the camera
// height is taken as 1 m and the baseline follows from the calibrated
// increment; distances are then metric up to that assumption. Regions are
// rectangles in the original image, chosen by looking at it.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/obstacle/xh/pipeline.h"
#include "services/obstacle/xh/stage_pictures.h"

namespace xhmap::xh {
namespace {

constexpr double kAssumedHeightM = 1.0;

std::string DataDir() {
  const char* source = std::getenv("XHMAP_SOURCE_DIR");
  return source ? std::string(source) + "/../shared/data/sidewalk" : std::string();
}

struct Region {
  const char* name;
  cv::Rect rect;  // original image coordinates
};

struct FrameRun {
  cv::Mat disparity;
  geometry::StereoIntrinsics geometry;
  geometry::RollPitch tilt;
  FloorCalibration calibration;
  PipelineOptions options;
};

// Loads a frame, calibrates its floor and sets up the pipeline; false (and
// a skip) when the data is not there.
bool Prepare(const std::string& frame, FrameRun& run) {
  const std::string path = DataDir() + "/left_" + frame + "_disp.pgm";
  run.disparity = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (run.disparity.empty() || run.disparity.type() != CV_8UC1) return false;
  CalibrationOptions co;
  co.min_disparity_px = 12.0;
  co.max_disparity_px = 248.0;
  co.level_width_px = 4.0;
  co.inlier_threshold_rows = 5.0;
  co.estimate_roll = true;
  // On this data the outer 5% of pixels near the floor line are curbs, grass
  // tufts and low clutter rather than floor noise.
  co.spread_quantile = 0.95;
  FloorCalibrator calibrator(co);
  calibrator.AddFrame(run.disparity);
  // 486 px at 640 columns, scaled to the frame's 512.
  run.geometry = geometry::StereoIntrinsics{486.0 * 512.0 / 640.0, 1.0, 255.5, 191.5};
  const CalibrationResult r = calibrator.Finish(run.geometry, geometry::RollPitch{});
  EXPECT_EQ(r.status, CalibrationStatus::kOk) << r.message;
  run.calibration = r.calibration;
  // Pitch from the calibrated horizon; baseline from increment = h / (B cos).
  const FloorBand& b = r.calibration.band;
  const double horizon = b.base_row_px - b.increment_rows_per_px * b.reference_disparity_px;
  const double pitch = std::atan((run.geometry.cy_px - horizon) / run.geometry.focal_px);
  run.geometry.baseline_m = kAssumedHeightM / (b.increment_rows_per_px * std::cos(pitch));
  run.tilt = geometry::RollPitch{0.0, pitch};
  run.calibration.pitch_rad = pitch;
  PipelineOptions& o = run.options;
  o.camera_height_m = kAssumedHeightM;
  o.calibration = run.calibration;
  o.xh_map.band_count = 16;
  o.xh_map.min_disparity_px = 24.0;
  o.xh_map.max_disparity_px = 240.0;
  o.xh_map.bin_width_px = 4.0;
  // Trees and bushes reach high; this data needs the whole image.
  o.height_band.top_fraction = 0.0;
  o.height_band.metric_enabled = false;
  o.grid.resolution_m = 0.2;
  o.grid.width_cells = 75;
  o.grid.height_cells = 60;
  o.grid.origin_y_m = -6.0;
  return true;
}

struct RegionResult {
  std::string name;
  int pixels = 0;            // valid, in the XH-map range
  int in_obstacle_cell = 0;  // their XH-map cell reaches the threshold
  int occupied = 0;          // the grid cell under them is occupied
  int free = 0;              // ... free
};

// Where the pixels of a region land: their XH-map cell (compensated column,
// disparity bin) and the grid cell of their point.
RegionResult Evaluate(const FrameRun& run, const PipelineResult& result, const Region& region) {
  const XhMapLayout& l = result.xh_map.layout;
  const ImageRotation rotation = RollCompensation(run.tilt.roll_rad, run.calibration.roll_rad,
                                                  run.geometry.cx_px, run.geometry.cy_px);
  GroundProjection projection;
  projection.geometry = run.geometry;
  projection.camera_height_m = kAssumedHeightM;
  projection.pitch_rad = run.tilt.pitch_rad;
  const double fb = run.geometry.focal_px * run.geometry.baseline_m;
  RegionResult r;
  r.name = region.name;
  for (int v = region.rect.y; v < region.rect.y + region.rect.height; ++v) {
    for (int u = region.rect.x; u < region.rect.x + region.rect.width; ++u) {
      const float d = run.disparity.at<std::uint8_t>(v, u);
      const int bin = l.BinOf(d);
      if (bin < 0) continue;
      double uc = 0.0, vc = 0.0;
      rotation.Forward(u, v, uc, vc);
      const int column = static_cast<int>(std::lround(uc));
      if (column < 0 || column >= l.image_width()) continue;
      ++r.pixels;
      const int cell = l.Index(l.BandOf(column), bin);
      r.in_obstacle_cell +=
          IsObstacleCell(result.xh_map.counts[cell], CellDisparity(result.xh_map, cell),
                         run.geometry.baseline_m, run.options.evidence);
      double x = 0.0, y = 0.0;
      projection.ToBase(uc, fb / d, x, y);
      int col = 0, row = 0;
      if (!result.grid.CellOf(x, y, col, row)) continue;
      const std::int8_t value = result.grid.At(col, row);
      r.occupied += value >= grid::kOccupancyObstacleMin;
      r.free += value == grid::kOccupancyFree;
    }
  }
  std::printf("%-28s pixels %5d  obstacle cells %5.1f%%  grid occupied %5.1f%%  free %5.1f%%\n",
              region.name, r.pixels, 100.0 * r.in_obstacle_cell / std::max(1, r.pixels),
              100.0 * r.occupied / std::max(1, r.pixels), 100.0 * r.free / std::max(1, r.pixels));
  return r;
}

void WritePictures(const std::string& frame, const FrameRun& run, Pipeline& pipeline,
                   const PipelineResult& result) {
  const char* dir = std::getenv("XHMAP_PICTURES_DIR");
  if (!dir) return;
  const std::string base = std::string(dir) + "/sidewalk_" + frame;
  pictures::WritePng(base + "_grid.png",
                     pictures::RenderOccupancyGrid(result.grid, DetectionMarks(result.detections)));
  pictures::WritePng(base + "_xhmap.png", pictures::RenderXhMap(result.xh_map, 12));
  ReferenceXhStage stage;
  const XhStageParams params = pipeline.StageParams(run.disparity.size(), run.geometry, run.tilt);
  XhMap map;
  XhStageStats stats;
  stage.Run(run.disparity, params, map, stats);
  pictures::WritePng(base + "_overlay.png", RenderFloorOverlay(stage, params, 250.0));
}

// Ground the grid must show free: nearly no pixel in an obstacle cell, none
// under an occupied grid cell, nine in ten under free ones.
void ExpectFreeGround(const RegionResult& r, int min_pixels) {
  SCOPED_TRACE(r.name);
  ASSERT_GT(r.pixels, min_pixels);
  EXPECT_LT(r.in_obstacle_cell, 0.02 * r.pixels);
  EXPECT_EQ(r.occupied, 0);
  EXPECT_GT(r.free, 0.9 * r.pixels);
}

// An obstacle: more than 'share' of its pixels in obstacle cells and under
// occupied grid cells.
void ExpectOccupied(const RegionResult& r, int min_pixels, double share) {
  SCOPED_TRACE(r.name);
  ASSERT_GT(r.pixels, min_pixels);
  EXPECT_GT(r.in_obstacle_cell, share * r.pixels);
  EXPECT_GT(r.occupied, share * r.pixels);
}

class SidewalkTest : public ::testing::Test {
 protected:
  // Calibrates and processes a frame and writes its pictures; false when the
  // data is not there.
  bool Run(const std::string& frame) {
    if (!Prepare(frame, run_)) return false;
    pipeline_.emplace(run_.options);
    result_ = &pipeline_->Process(run_.disparity, run_.geometry, run_.tilt);
    WritePictures(frame, run_, *pipeline_, *result_);
    return true;
  }

  RegionResult Evaluate(const Region& region) const { return xh::Evaluate(run_, *result_, region); }

  FrameRun run_;
  std::optional<Pipeline> pipeline_;
  const PipelineResult* result_ = nullptr;
};

TEST_F(SidewalkTest, Frame4061PavementFreeBushesAndTreeOccupied) {
  if (!Run("4061")) GTEST_SKIP() << "no sidewalk data under " << DataDir();
  // The rig is rolled a few degrees; the calibration finds it.
  EXPECT_GT(std::abs(run_.calibration.estimated_roll_rad), 0.02);
  EXPECT_GT(run_.calibration.inlier_fraction, 0.7);
  // Near cobblestones in front of the camera, left of the grass.
  ExpectFreeGround(Evaluate({"near pavement", {100, 300, 180, 70}}), 8000);
  // Far pavement under the trees, and the grass on the right: ground too.
  const RegionResult far = Evaluate({"middle pavement", {150, 240, 150, 40}});
  EXPECT_LT(far.in_obstacle_cell, 0.05 * far.pixels);
  const RegionResult grass = Evaluate({"grass, right", {360, 250, 130, 60}});
  EXPECT_LT(grass.in_obstacle_cell, 0.1 * grass.pixels);
  // The bush on the left and the tree trunk on the right.
  ExpectOccupied(Evaluate({"bush, left", {5, 165, 55, 70}}), 2000, 0.8);
  ExpectOccupied(Evaluate({"tree trunk, right", {410, 60, 25, 110}}), 1000, 0.8);
}

TEST_F(SidewalkTest, Frame5642PavementFreeWallTreesShrubsOccupied) {
  if (!Run("5642")) GTEST_SKIP() << "no sidewalk data under " << DataDir();
  EXPECT_GT(std::abs(run_.calibration.estimated_roll_rad), 0.05);
  EXPECT_GT(run_.calibration.inlier_fraction, 0.8);
  ExpectFreeGround(Evaluate({"near pavement", {120, 300, 200, 70}}), 8000);
  // Ground: the grass on the right is removed with the pavement.
  const RegionResult grass = Evaluate({"grass, right", {420, 300, 80, 70}});
  ASSERT_GT(grass.pixels, 3000);
  EXPECT_LT(grass.in_obstacle_cell, 0.02 * grass.pixels);
  // The building wall on the right, the small trees on the left and the
  // shrubs in front of the building (about a third of their pixels, the
  // lowest, lie within the floor spread at that distance).
  ExpectOccupied(Evaluate({"building wall", {440, 60, 50, 100}}), 3000, 0.9);
  const RegionResult trees = Evaluate({"trees, left", {60, 95, 60, 40}});
  ASSERT_GT(trees.pixels, 100);
  EXPECT_GT(trees.in_obstacle_cell, 0.7 * trees.pixels);
  ExpectOccupied(Evaluate({"shrubs by the wall", {305, 128, 35, 20}}), 400, 0.6);
}

}  // namespace
}  // namespace xhmap::xh
