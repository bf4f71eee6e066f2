#include "services/obstacle/xh/xh_options.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "services/common/geometry/angles.h"
#include "services/common/testing/error_of.h"

namespace xhmap::xh {
namespace {

constexpr double kPrecision = 1e-9;

using config::ConfigError;
using config::Dictionary;

std::string ConfigDir() { return XHMAP_CONFIG_DIR; }

using xhmap::testing::ErrorOf;

// The shipped pipeline file with one line replaced.
std::string PipelineWith(const std::string& from, const std::string& to) {
  std::ifstream in(ConfigDir() + "/pipeline.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Loads YAML text as if it were a file in the config folder (for the
// relative calibration path).
PipelineOptions FromText(const std::string& text) {
  const Dictionary d = Dictionary::LoadString(text, ConfigDir() + "/test_pipeline.yaml");
  PipelineOptions o = CreatePipelineOptions(d);
  d.CheckAllKeysUsed();
  return o;
}

TEST(XhOptionsTest, ShippedPipelineLoads) {
  const PipelineOptions o = LoadPipelineOptions(ConfigDir() + "/pipeline.yaml");
  EXPECT_NEAR(o.camera_height_m, 0.6, kPrecision);
  EXPECT_EQ(o.xh_map.band_count, 20);
  EXPECT_NEAR(o.xh_map.min_disparity_px, 9.0, kPrecision);
  EXPECT_NEAR(o.xh_map.max_disparity_px, 40.0, kPrecision);
  EXPECT_EQ(o.floor_mode, FloorMode::kProfile);
  EXPECT_NEAR(o.profile.slope_limit_rad, 10.0 * geometry::kRadPerDeg, kPrecision);
  EXPECT_NEAR(o.profile.knot_spacing_m, 0.5, kPrecision);
  EXPECT_NEAR(o.depth_fold.window_sigmas, 2.0, kPrecision);
  EXPECT_NEAR(o.depth_fold.ratio, 0.65, kPrecision);
  EXPECT_NEAR(o.calibration.pitch_rad, 0.1, kPrecision);
  EXPECT_NEAR(o.calibration.band.increment_rows_per_px, 0.6 / (0.12 * std::cos(0.1)), 1e-6);
  EXPECT_NEAR(o.height_band.top_fraction, 0.3333, kPrecision);
  EXPECT_EQ(o.grid.width_cells, 80);
  EXPECT_NEAR(o.grid.origin_y_m, -4.0, kPrecision);
  EXPECT_NEAR(o.evidence.occupied_min_area_m2, 0.004, kPrecision);
  EXPECT_EQ(o.evidence.cell_values, CellValues::kTrinary);
  EXPECT_TRUE(o.floor_roll.enabled);
  EXPECT_EQ(o.floor_roll.column_step, 16);
  EXPECT_EQ(o.floor_roll.row_step, 8);
  EXPECT_NEAR(o.floor_roll.window_rows, 40.0, kPrecision);
  EXPECT_EQ(o.floor_roll.min_inliers, 150);
  EXPECT_NEAR(o.floor_roll.max_rms_rows, 4.0, kPrecision);
  EXPECT_NEAR(o.floor_roll.max_residual_rad, 0.1745, kPrecision);
  EXPECT_NO_THROW(Pipeline{o});
}

// The floor_roll keys are read, and bad values name their key.
TEST(XhOptionsTest, FloorRollKeys) {
  const PipelineOptions off = FromText(
      PipelineWith("  enabled: true\n  column_step: 16", "  enabled: false\n  column_step: 4"));
  EXPECT_FALSE(off.floor_roll.enabled);
  EXPECT_EQ(off.floor_roll.column_step, 4);
  for (const auto& [from, to, key] :
       {std::tuple{"column_step: 16", "column_step: 0", "floor_roll.column_step"},
        std::tuple{"row_step: 8", "row_step: 65", "floor_roll.row_step"},
        std::tuple{"window_rows: 40", "window_rows: 0.5", "floor_roll.window_rows"},
        std::tuple{"min_inliers: 150", "min_inliers: 2", "floor_roll.min_inliers"},
        std::tuple{"max_rms_rows: 4.0", "max_rms_rows: abc", "floor_roll.max_rms_rows"},
        std::tuple{"max_residual_rad: 0.1745", "max_residual_rad: 0.5",
                   "floor_roll.max_residual_rad"},
        std::tuple{"max_residual_rad: 0.1745", "max_residual_rad: 0.1745\n  extra: 1",
                   "floor_roll.extra: unknown key"}}) {
    // Structured bindings cannot be captured in C++17 (clang refuses it).
    const std::string before = from, after = to;
    EXPECT_NE(ErrorOf<ConfigError>([&] { FromText(PipelineWith(before, after)); }).find(key),
              std::string::npos)
        << to;
  }
}

TEST(XhOptionsTest, CellValuesChoice) {
  EXPECT_EQ(
      FromText(PipelineWith("cell_values: trinary", "cell_values: graded")).evidence.cell_values,
      CellValues::kGraded);
  // Left out: trinary, what Nav2 reads with its defaults.
  EXPECT_EQ(FromText(PipelineWith("  cell_values: trinary\n", "")).evidence.cell_values,
            CellValues::kTrinary);
  const std::string error = ErrorOf<ConfigError>(
      [] { FromText(PipelineWith("cell_values: trinary", "cell_values: binary")); });
  EXPECT_NE(error.find("evidence.cell_values"), std::string::npos) << error;
  EXPECT_NE(error.find("graded"), std::string::npos) << error;
}

TEST(XhOptionsTest, PoolingIsAChoice) {
  EXPECT_FALSE(FromText(PipelineWith("", "")).evidence.pool_in_grid_cells);
  EXPECT_TRUE(FromText(PipelineWith("pool_in_grid_cells: false", "pool_in_grid_cells: true"))
                  .evidence.pool_in_grid_cells);
  EXPECT_FALSE(
      FromText(PipelineWith("  pool_in_grid_cells: false\n", "")).evidence.pool_in_grid_cells);
  const std::string error = ErrorOf<ConfigError>(
      [] { FromText(PipelineWith("pool_in_grid_cells: false", "pool_in_grid_cells: 3")); });
  EXPECT_NE(error.find("evidence.pool_in_grid_cells"), std::string::npos) << error;
}

TEST(XhOptionsTest, ShippedCalibrationLoads) {
  const FloorCalibration c = LoadFloorCalibration(ConfigDir() + "/floor_calibration.yaml");
  EXPECT_NEAR(c.band.reference_disparity_px, 9.0, kPrecision);
  EXPECT_NEAR(c.band.spread_rows, 6.0, kPrecision);
  EXPECT_EQ(c.image_width, 640);
  EXPECT_NEAR(c.geometry.focal_px, 486.0, kPrecision);
}

TEST(XhOptionsTest, CalibrationRoundTrip) {
  FloorCalibration c;
  c.band = FloorBand{4.5, 123.456789012, 5.5, 7.25};
  c.roll_rad = -0.0123;
  c.pitch_rad = 0.0987;
  c.geometry = geometry::StereoIntrinsics{700.5, 0.537, 601.9, 183.1};
  c.image_width = 1226;
  c.image_height = 370;
  c.frames = 12;
  c.levels_used = 40;
  c.inlier_levels = 38;
  c.inlier_fraction = 0.95;
  c.rms_residual_rows = 0.31;
  c.floor_pixel_fraction = 0.62;
  const std::string path = ::testing::TempDir() + "/xh_floor_calibration.yaml";
  SaveFloorCalibration(path, c);
  const FloorCalibration r = LoadFloorCalibration(path);
  EXPECT_NEAR(r.band.base_row_px, c.band.base_row_px, 1e-8);
  EXPECT_NEAR(r.band.increment_rows_per_px, 5.5, kPrecision);
  EXPECT_NEAR(r.band.spread_rows, 7.25, kPrecision);
  EXPECT_NEAR(r.band.reference_disparity_px, 4.5, kPrecision);
  EXPECT_NEAR(r.roll_rad, -0.0123, kPrecision);
  EXPECT_NEAR(r.pitch_rad, 0.0987, kPrecision);
  EXPECT_NEAR(r.geometry.baseline_m, 0.537, kPrecision);
  EXPECT_EQ(r.image_width, 1226);
  EXPECT_EQ(r.inlier_levels, 38);
  EXPECT_NEAR(r.floor_pixel_fraction, 0.62, kPrecision);
  std::remove(path.c_str());
  EXPECT_THROW(SaveFloorCalibration("/nonexistent-dir/x.yaml", c), std::runtime_error);
}

TEST(XhOptionsTest, BadValuesNameTheirKeyPath) {
  EXPECT_NE(ErrorOf<ConfigError>([] {
              FromText(PipelineWith("min_height_m: 0.10", "min_height_m: 2.50"));
            }).find("height_band.min_height_m: must be below max_height_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf<ConfigError>([] {
              FromText(PipelineWith("max_disparity_px: 40.0", "max_disparity_px: 40.5"));
            }).find("xh_map.max_disparity_px"),
            std::string::npos);
  EXPECT_NE(ErrorOf<ConfigError>([] {
              FromText(PipelineWith("band_count: 20", "band_count: 0"));
            }).find("xh_map.band_count"),
            std::string::npos);
  EXPECT_NE(ErrorOf<ConfigError>([] {
              FromText(PipelineWith("saturation_area_m2: 0.05", "saturation_area_m2: 0.001"));
            }).find("evidence.saturation_area_m2"),
            std::string::npos);
  EXPECT_NE(ErrorOf<ConfigError>([] {
              FromText(PipelineWith("mode: profile ", "mode: magic "));
            }).find("floor.mode"),
            std::string::npos);
  EXPECT_NE(ErrorOf<ConfigError>([] {
              FromText(PipelineWith("resolution_m: 0.1", "resolution_m: -1"));
            }).find("grid.resolution_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf<ConfigError>([] {
              FromText(PipelineWith("top_fraction: 0.3333", "top_fraction: 0.3333\n  sky: 1"));
            }).find("height_band.sky: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf<ConfigError>([] {
              FromText(PipelineWith("calibration_file: floor_calibration.yaml",
                                    "calibration_file: missing.yaml"));
            }).find("floor.calibration_file"),
            std::string::npos);
}

TEST(XhOptionsTest, OtherFloorModes) {
  const PipelineOptions online = FromText(PipelineWith("mode: profile ", "mode: online "));
  EXPECT_EQ(online.floor_mode, FloorMode::kOnline);
  EXPECT_NEAR(online.online.spread_rows, 6.0, kPrecision);
  EXPECT_EQ(online.online.column_step, 2);
  const PipelineOptions none = FromText(PipelineWith("mode: profile ", "mode: none "));
  EXPECT_EQ(none.floor_mode, FloorMode::kNone);
  const PipelineOptions calibrated = FromText(PipelineWith("mode: profile ", "mode: calibrated "));
  EXPECT_EQ(calibrated.floor_mode, FloorMode::kCalibrated);
  const PipelineOptions profile = FromText(
      PipelineWith("slope_limit_deg: 10.0", "slope_limit_deg: 12\n    rows_per_segment: 9"));
  EXPECT_EQ(profile.floor_mode, FloorMode::kProfile);
  EXPECT_NEAR(profile.profile.slope_limit_rad, 12.0 * geometry::kRadPerDeg, kPrecision);
  EXPECT_EQ(profile.profile.rows_per_segment, 9);
  EXPECT_NEAR(profile.calibration.band.spread_rows, 6.0, kPrecision);  // the calibration is read
  // Bounds: 40 degrees taken, 40.5 refused; spreads must be ordered.
  EXPECT_NO_THROW(FromText(PipelineWith("slope_limit_deg: 10.0", "slope_limit_deg: 40")));
  const std::string steep = ErrorOf<ConfigError>(
      [] { FromText(PipelineWith("slope_limit_deg: 10.0", "slope_limit_deg: 40.5")); });
  EXPECT_NE(steep.find("floor.profile.slope_limit_deg"), std::string::npos) << steep;
  const std::string spreads = ErrorOf<ConfigError>([] {
    FromText(PipelineWith("min_spread_px: 0.5", "min_spread_px: 2\n    max_spread_px: 1"));
  });
  EXPECT_NE(spreads.find("max_spread_px"), std::string::npos) << spreads;
  const std::string unknown = ErrorOf<ConfigError>(
      [] { FromText(PipelineWith("knot_spacing_m: 0.5", "knot_spacing_m: 0.5\n    slope: 3")); });
  EXPECT_NE(unknown.find("slope"), std::string::npos) << unknown;
  const std::string ratio = ErrorOf<ConfigError>(
      [] { FromText(PipelineWith("depth_fold_ratio: 0.65", "depth_fold_ratio: 1.5")); });
  EXPECT_NE(ratio.find("evidence.depth_fold_ratio"), std::string::npos) << ratio;
}

TEST(XhOptionsTest, BadCalibrationFilesNameTheirKeys) {
  const std::string path = ::testing::TempDir() + "/xh_bad_calibration.yaml";
  auto write = [&](const std::string& text) { std::ofstream(path) << text; };
  FloorCalibration c;
  c.band = FloorBand{9.0, 236.0, 5.0, 6.0};
  c.geometry = geometry::StereoIntrinsics{};
  c.image_width = 640;
  c.image_height = 480;
  std::string text = FloorCalibrationYaml(c);
  write(text.replace(text.find("increment_rows_per_px: 5"), 24, "increment_rows_per_px: -5"));
  EXPECT_NE(ErrorOf<ConfigError>([&] {
              LoadFloorCalibration(path);
            }).find("floor_band.increment_rows_per_px"),
            std::string::npos);
  text = FloorCalibrationYaml(c);
  write(text.replace(text.find("pitch_rad: 0"), 12, "pitch_rad: 3"));
  EXPECT_NE(ErrorOf<ConfigError>([&] { LoadFloorCalibration(path); }).find("tilt.pitch_rad"),
            std::string::npos);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace xhmap::xh
