// xhmap-detect on real disparity (shared/data/sidewalk; skips when it is
// not there), set up as services/obstacle/xh/sidewalk_test.cpp sets up the
// pipeline: the floor calibrated from the frame itself by xhmap-calibrate,
// a camera height of 1 m and the baseline that follows from the calibrated
// increment. Its regions (rectangles in the image) must land where that
// test expects them in the grid the program writes.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/common/grid/cell_values.h"
#include "services/common/testing/run_program.h"
#include "services/common/testing/temp_dir.h"
#include "services/obstacle/xh/ground_projection.h"
#include "services/obstacle/xh/roll_compensation.h"
#include "services/obstacle/xh/xh_options.h"

namespace xhmap::obstacle {
namespace {

constexpr double kFocalPx = 486.0 * 512.0 / 640.0;  // 486 px at 640 columns
constexpr double kHeightM = 1.0;
// The grid of the pipeline file below: 0.2 m cells, 75 along x from 0, 60
// along y from -6 m.
constexpr double kResolutionM = 0.2;
constexpr double kOriginYM = -6.0;

std::string DataDir() {
  const char* source = std::getenv("XHMAP_SOURCE_DIR");
  return source ? std::string(source) + "/../shared/data/sidewalk" : std::string();
}

constexpr char kPipeline[] =
    "camera: {height_m: 1.0}\n"
    "xh_map: {band_count: 16, min_disparity_px: 24, max_disparity_px: 240, bin_width_px: 4}\n"
    "floor: {mode: calibrated, calibration_file: floor.yaml}\n"
    "height_band: {top_fraction: 0, metric: false, min_height_m: 0.1, max_height_m: 2.0}\n"
    "evidence: {occupied_min_count: 25, occupied_min_area_m2: 0.004, saturation_area_m2: 0.05}\n"
    "grid: {resolution_m: 0.2, width_cells: 75, height_cells: 60, origin_x_m: 0, "
    "origin_y_m: -6}\n";

struct Share {
  int pixels = 0;    // valid, in the XH-map range, landing in the grid
  int occupied = 0;  // under an occupied cell
  int free = 0;      // under a free one
};

class DetectDataTest : public ::testing::Test {
 protected:
  DetectDataTest() : dir_("detect_data") {}

  // Calibrates the frame, runs xhmap-detect on it; false when the data is
  // not there.
  bool Run(const std::string& frame) {
    disparity_path_ = DataDir() + "/left_" + frame + "_disp.pgm";
    disparity_ = cv::imread(disparity_path_, cv::IMREAD_UNCHANGED);
    if (disparity_.empty()) return false;
    const std::string measured = dir_.File("measured.yaml");
    const testing::ProgramRun calibrate = testing::RunProgram(
        XHMAP_CALIBRATE_BINARY,
        "--focal " + std::to_string(kFocalPx) +
            " --baseline 1 --min-disparity 12 --max-disparity 248 --level-width 4"
            " --inlier-threshold 5 --estimate-roll --spread-quantile 0.95 --quiet --output " +
            measured + " " + disparity_path_);
    EXPECT_EQ(calibrate.status, 0) << calibrate.err;
    xh::FloorCalibration c = xh::LoadFloorCalibration(measured);
    // Pitch from the calibrated horizon; baseline from increment = h / (B cos).
    const xh::FloorBand& b = c.band;
    const double horizon = b.base_row_px - b.increment_rows_per_px * b.reference_disparity_px;
    cy_ = c.geometry.cy_px;
    cx_ = c.geometry.cx_px;
    pitch_ = std::atan((cy_ - horizon) / kFocalPx);
    baseline_ = kHeightM / (b.increment_rows_per_px * std::cos(pitch_));
    calibrated_roll_ = c.roll_rad;
    c.pitch_rad = pitch_;
    xh::SaveFloorCalibration(dir_.File("floor.yaml"), c);
    dir_.Write("pipeline.yaml", kPipeline);
    const std::string config =
        dir_.Write("obstacle.yaml", "obstacle:\n  pipeline_file: pipeline.yaml\n");
    out_ = dir_.File("out");
    char numbers[160];
    std::snprintf(numbers, sizeof(numbers),
                  " --focal %.17g --baseline %.17g --roll 0 --pitch %.17g", kFocalPx, baseline_,
                  pitch_);
    run_ = testing::RunProgram(XHMAP_DETECT_BINARY,
                               "--config " + config + numbers +
                                   " --disparity-format plain8 --summary --output " + out_ + " " +
                                   disparity_path_);
    cells_ = cv::imread(out_ + "/frame_000000_cells.pgm", cv::IMREAD_UNCHANGED);
    return true;
  }

  // Where the region's pixels land in the grid the program wrote.
  Share Evaluate(const cv::Rect& region) const {
    const xh::ImageRotation rotation = xh::RollCompensation(0.0, calibrated_roll_, cx_, cy_);
    xh::GroundProjection projection;
    projection.geometry = geometry::StereoIntrinsics{kFocalPx, baseline_, cx_, cy_};
    projection.camera_height_m = kHeightM;
    projection.pitch_rad = pitch_;
    Share s;
    for (int v = region.y; v < region.y + region.height; ++v) {
      for (int u = region.x; u < region.x + region.width; ++u) {
        const double d = disparity_.at<std::uint8_t>(v, u);
        if (d < 22.0 || d >= 242.0) continue;  // the XH map's bin edges
        double uc = 0.0, vc = 0.0;
        rotation.Forward(u, v, uc, vc);
        double x = 0.0, y = 0.0;
        projection.ToBase(uc, kFocalPx * baseline_ / d, x, y);
        const int col = static_cast<int>(std::floor(x / kResolutionM));
        const int row = static_cast<int>(std::floor((y - kOriginYM) / kResolutionM));
        if (col < 0 || row < 0 || col >= cells_.cols || row >= cells_.rows) continue;
        const int value = static_cast<std::int8_t>(cells_.at<std::uint8_t>(row, col));
        ++s.pixels;
        s.occupied += value >= grid::kOccupancyObstacleMin;
        s.free += value == grid::kOccupancyFree;
      }
    }
    std::printf("region (%d,%d %dx%d): pixels %d, occupied %.1f%%, free %.1f%%\n", region.x,
                region.y, region.width, region.height, s.pixels,
                100.0 * s.occupied / std::max(1, s.pixels), 100.0 * s.free / std::max(1, s.pixels));
    return s;
  }

  void ExpectFiles() const {
    ASSERT_EQ(run_.status, 0) << run_.err;
    for (const char* name : {"frame_000000_grid.png", "frame_000000_xhmap.png",
                             "frame_000000_floor.png", "obstacles.csv"}) {
      EXPECT_TRUE(std::filesystem::is_regular_file(out_ + "/" + name)) << name;
    }
    ASSERT_EQ(cells_.size(), cv::Size(75, 60));
    EXPECT_NE(run_.out.find("frames with obstacles: 1\n"), std::string::npos) << run_.out;
  }

  testing::TempDir dir_;
  std::string disparity_path_;
  cv::Mat disparity_;
  double cx_ = 0.0, cy_ = 0.0, pitch_ = 0.0, baseline_ = 0.0, calibrated_roll_ = 0.0;
  std::string out_;
  testing::ProgramRun run_;
  cv::Mat cells_;
};

void ExpectFreeGround(const Share& s, int min_pixels) {
  ASSERT_GT(s.pixels, min_pixels);
  EXPECT_EQ(s.occupied, 0);
  EXPECT_GT(s.free, 0.9 * s.pixels);
}

void ExpectOccupied(const Share& s, int min_pixels, double share) {
  ASSERT_GT(s.pixels, min_pixels);
  EXPECT_GT(s.occupied, share * s.pixels);
}

TEST_F(DetectDataTest, Frame4061PavementFreeBushAndTreeOccupied) {
  if (!Run("4061")) GTEST_SKIP() << "no sidewalk data under " << DataDir();
  ExpectFiles();
  {
    SCOPED_TRACE("near pavement");
    ExpectFreeGround(Evaluate({100, 300, 180, 70}), 8000);
  }
  {
    SCOPED_TRACE("bush, left");
    ExpectOccupied(Evaluate({5, 165, 55, 70}), 2000, 0.8);
  }
  {
    SCOPED_TRACE("tree trunk, right");
    ExpectOccupied(Evaluate({410, 60, 25, 110}), 1000, 0.8);
  }
}

TEST_F(DetectDataTest, Frame5642PavementFreeWallAndShrubsOccupied) {
  if (!Run("5642")) GTEST_SKIP() << "no sidewalk data under " << DataDir();
  ExpectFiles();
  {
    SCOPED_TRACE("near pavement");
    ExpectFreeGround(Evaluate({120, 300, 200, 70}), 8000);
  }
  {
    SCOPED_TRACE("building wall");
    ExpectOccupied(Evaluate({440, 60, 50, 100}), 3000, 0.9);
  }
  {
    SCOPED_TRACE("shrubs by the wall");
    ExpectOccupied(Evaluate({305, 128, 35, 20}), 400, 0.6);
  }
}

}  // namespace
}  // namespace xhmap::obstacle
