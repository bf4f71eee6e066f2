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

TEST(SidewalkTest, Frame4061PavementFreeBushesAndTreeOccupied) {
  FrameRun run;
  if (!Prepare("4061", run)) GTEST_SKIP() << "no sidewalk data under " << DataDir();
  Pipeline pipeline(run.options);
  const PipelineResult& result = pipeline.Process(run.disparity, run.geometry, run.tilt);
  WritePictures("4061", run, pipeline, result);
  // The rig is rolled a few degrees; the calibration finds it.
  EXPECT_GT(std::abs(run.calibration.estimated_roll_rad), 0.02);
  EXPECT_GT(run.calibration.inlier_fraction, 0.7);
  // Near cobblestones in front of the camera, left of the grass.
  const RegionResult pavement = Evaluate(run, result, {"near pavement", {100, 300, 180, 70}});
  ASSERT_GT(pavement.pixels, 8000);
  EXPECT_LT(pavement.in_obstacle_cell, 0.02 * pavement.pixels);
  EXPECT_EQ(pavement.occupied, 0);
  EXPECT_GT(pavement.free, 0.9 * pavement.pixels);
  // Far pavement under the trees, and the grass on the right: ground too.
  const RegionResult far = Evaluate(run, result, {"middle pavement", {150, 240, 150, 40}});
  EXPECT_LT(far.in_obstacle_cell, 0.05 * far.pixels);
  const RegionResult grass = Evaluate(run, result, {"grass, right", {360, 250, 130, 60}});
  EXPECT_LT(grass.in_obstacle_cell, 0.1 * grass.pixels);
  // The bush on the left and the tree trunk on the right.
  const RegionResult bush = Evaluate(run, result, {"bush, left", {5, 165, 55, 70}});
  ASSERT_GT(bush.pixels, 2000);
  EXPECT_GT(bush.in_obstacle_cell, 0.8 * bush.pixels);
  EXPECT_GT(bush.occupied, 0.8 * bush.pixels);
  const RegionResult trunk = Evaluate(run, result, {"tree trunk, right", {410, 60, 25, 110}});
  ASSERT_GT(trunk.pixels, 1000);
  EXPECT_GT(trunk.in_obstacle_cell, 0.8 * trunk.pixels);
  EXPECT_GT(trunk.occupied, 0.8 * trunk.pixels);
}

TEST(SidewalkTest, Frame5642PavementFreeWallTreesShrubsOccupied) {
  FrameRun run;
  if (!Prepare("5642", run)) GTEST_SKIP() << "no sidewalk data under " << DataDir();
  Pipeline pipeline(run.options);
  const PipelineResult& result = pipeline.Process(run.disparity, run.geometry, run.tilt);
  WritePictures("5642", run, pipeline, result);
  EXPECT_GT(std::abs(run.calibration.estimated_roll_rad), 0.05);
  EXPECT_GT(run.calibration.inlier_fraction, 0.8);
  const RegionResult pavement = Evaluate(run, result, {"near pavement", {120, 300, 200, 70}});
  ASSERT_GT(pavement.pixels, 8000);
  EXPECT_LT(pavement.in_obstacle_cell, 0.02 * pavement.pixels);
  EXPECT_EQ(pavement.occupied, 0);
  EXPECT_GT(pavement.free, 0.9 * pavement.pixels);
  // Ground: the grass on the right is removed with the pavement.
  const RegionResult grass = Evaluate(run, result, {"grass, right", {420, 300, 80, 70}});
  ASSERT_GT(grass.pixels, 3000);
  EXPECT_LT(grass.in_obstacle_cell, 0.02 * grass.pixels);
  // The building wall on the right, the small trees on the left and the
  // shrubs in front of the building (about a third of their pixels, the
  // lowest, lie within the floor spread at that distance).
  const RegionResult wall = Evaluate(run, result, {"building wall", {440, 60, 50, 100}});
  ASSERT_GT(wall.pixels, 3000);
  EXPECT_GT(wall.in_obstacle_cell, 0.9 * wall.pixels);
  EXPECT_GT(wall.occupied, 0.9 * wall.pixels);
  const RegionResult trees = Evaluate(run, result, {"trees, left", {60, 95, 60, 40}});
  ASSERT_GT(trees.pixels, 100);
  EXPECT_GT(trees.in_obstacle_cell, 0.7 * trees.pixels);
  const RegionResult shrubs = Evaluate(run, result, {"shrubs by the wall", {305, 128, 35, 20}});
  ASSERT_GT(shrubs.pixels, 400);
  EXPECT_GT(shrubs.in_obstacle_cell, 0.6 * shrubs.pixels);
  EXPECT_GT(shrubs.occupied, 0.6 * shrubs.pixels);
}

}  // namespace
}  // namespace xhmap::xh
