#include "services/obstacle/xh/xh_options.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "services/common/geometry/angles.h"

namespace xhmap::xh {
namespace {

using config::ConfigError;
using config::Dictionary;
using config::Range;

constexpr double kMaxTiltRad = 1.0;

Range<double> Positive() { return {1e-12, std::numeric_limits<double>::max()}; }
Range<double> NonNegative() { return Range<double>::AtLeast(0.0); }

std::string Directory(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

XhMapOptions ReadXhMap(const Dictionary& d) {
  XhMapOptions o;
  o.band_count = d.GetInt("band_count", {1, 255});
  o.min_disparity_px = d.GetDouble("min_disparity_px", Positive());
  o.max_disparity_px = d.GetDouble("max_disparity_px", Positive());
  o.bin_width_px = d.GetDouble("bin_width_px", o.bin_width_px, Positive());
  if (o.max_disparity_px < o.min_disparity_px) {
    throw d.Error("max_disparity_px", "must not be below min_disparity_px");
  }
  if (o.min_disparity_px - 0.5 * o.bin_width_px <= 0.0) {
    throw d.Error("min_disparity_px", "the first bin must lie above 0 px (> bin_width_px / 2)");
  }
  const double steps = (o.max_disparity_px - o.min_disparity_px) / o.bin_width_px;
  if (std::abs(steps - std::round(steps)) > 1e-6) {
    throw d.Error("max_disparity_px", "max - min must be a whole number of bin_width_px");
  }
  if (std::round(steps) + 1 > 254) throw d.Error("max_disparity_px", "at most 254 bins");
  return o;
}

OnlineGroundOptions ReadOnline(const Dictionary& d) {
  OnlineGroundOptions o;
  o.min_disparity_px = d.GetDouble("min_disparity_px", o.min_disparity_px, Positive());
  o.max_disparity_px = d.GetDouble("max_disparity_px", o.max_disparity_px, Positive());
  o.level_width_px = d.GetDouble("level_width_px", o.level_width_px, Positive());
  o.column_step = d.GetInt("column_step", o.column_step, {1, 64});
  o.min_level_pixels = d.GetInt("min_level_pixels", o.min_level_pixels, Range<int>::AtLeast(1));
  o.inlier_threshold_rows =
      d.GetDouble("inlier_threshold_rows", o.inlier_threshold_rows, Positive());
  o.min_increment_rows_per_px =
      d.GetDouble("min_increment_rows_per_px", o.min_increment_rows_per_px, Positive());
  o.max_increment_rows_per_px =
      d.GetDouble("max_increment_rows_per_px", o.max_increment_rows_per_px, Positive());
  o.min_inlier_levels = d.GetInt("min_inlier_levels", o.min_inlier_levels, {2, 1024});
  o.min_inlier_fraction = d.GetDouble("min_inlier_fraction", o.min_inlier_fraction, {0.0, 1.0});
  o.spread_rows = d.GetDouble("spread_rows", o.spread_rows, NonNegative());
  if (o.max_disparity_px <= o.min_disparity_px) {
    throw d.Error("max_disparity_px", "must be above min_disparity_px");
  }
  if (o.min_disparity_px - 0.5 * o.level_width_px <= 0.0) {
    throw d.Error("min_disparity_px", "must exceed level_width_px / 2");
  }
  if ((o.max_disparity_px - o.min_disparity_px) / o.level_width_px > 255) {
    throw d.Error("max_disparity_px", "at most 256 levels");
  }
  if (o.max_increment_rows_per_px <= o.min_increment_rows_per_px) {
    throw d.Error("max_increment_rows_per_px", "must be above min_increment_rows_per_px");
  }
  return o;
}

FloorCalibration ReadCalibration(const Dictionary& d) {
  FloorCalibration c;
  const Dictionary band = d.GetDictionary("floor_band");
  c.band.reference_disparity_px = band.GetDouble("reference_disparity_px", Positive());
  c.band.base_row_px = band.GetDouble("base_row_px");
  c.band.increment_rows_per_px = band.GetDouble("increment_rows_per_px", Positive());
  c.band.spread_rows = band.GetDouble("spread_rows", NonNegative());
  const Dictionary tilt = d.GetDictionary("tilt");
  c.roll_rad = tilt.GetDouble("roll_rad", {-kMaxTiltRad, kMaxTiltRad});
  c.pitch_rad = tilt.GetDouble("pitch_rad", {-kMaxTiltRad, kMaxTiltRad});
  const Dictionary camera = d.GetDictionary("camera");
  c.geometry.focal_px = camera.GetDouble("focal_px", Positive());
  c.geometry.baseline_m = camera.GetDouble("baseline_m", Positive());
  c.geometry.cx_px = camera.GetDouble("cx_px");
  c.geometry.cy_px = camera.GetDouble("cy_px");
  c.image_width = camera.GetInt("width", {1, 32767});
  c.image_height = camera.GetInt("height", {1, 65535});
  if (const auto q = d.GetOptionalDictionary("quality")) {
    c.frames = q->GetInt("frames", 0, Range<int>::AtLeast(0));
    c.levels_used = q->GetInt("levels_used", 0, Range<int>::AtLeast(0));
    c.inlier_levels = q->GetInt("inlier_levels", 0, Range<int>::AtLeast(0));
    c.inlier_fraction = q->GetDouble("inlier_fraction", 0.0, {0.0, 1.0});
    c.rms_residual_rows = q->GetDouble("rms_residual_rows", 0.0, NonNegative());
    c.floor_pixel_fraction = q->GetDouble("floor_pixel_fraction", 0.0, {0.0, 1.0});
    c.estimated_roll_rad = q->GetDouble("estimated_roll_rad", 0.0, {-kMaxTiltRad, kMaxTiltRad});
    if (c.inlier_levels > c.levels_used) {
      throw q->Error("inlier_levels", "must not exceed levels_used");
    }
  }
  return c;
}

GroundProfileOptions ReadProfile(const Dictionary& p) {
  GroundProfileOptions o;
  o.slope_limit_rad =
      geometry::kRadPerDeg *
      p.GetDouble("slope_limit_deg", geometry::DegreesFromRadians(o.slope_limit_rad), {0.0, 40.0});
  o.knot_spacing_m = p.GetDouble("knot_spacing_m", o.knot_spacing_m, {0.05, 10.0});
  o.column_step = p.GetInt("column_step", o.column_step, {1, 64});
  o.row_step = p.GetInt("row_step", o.row_step, {1, 16});
  o.rows_per_segment = p.GetInt("rows_per_segment", o.rows_per_segment, {1, 1000});
  o.noise_sigmas = p.GetDouble("noise_sigmas", o.noise_sigmas, {0.5, 10.0});
  o.min_spread_px = p.GetDouble("min_spread_px", o.min_spread_px, {0.0, 20.0});
  o.max_spread_px = p.GetDouble("max_spread_px", o.max_spread_px, {0.0, 20.0});
  if (o.max_spread_px < o.min_spread_px) {
    throw p.Error("max_spread_px", "must be at least min_spread_px");
  }
  o.initial_noise_px = p.GetDouble("initial_noise_px", o.initial_noise_px, {0.02, 3.0});
  o.min_support_fraction = p.GetDouble("min_support_fraction", o.min_support_fraction, {0.0, 1.0});
  o.min_support_pixels =
      p.GetInt("min_support_pixels", o.min_support_pixels, Range<int>::AtLeast(1));
  o.max_height_m = p.GetDouble("max_height_m", o.max_height_m, {0.01, 100.0});
  return o;
}

std::string Number(double x) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.12g", x);
  return text;
}

}  // namespace

PipelineOptions CreatePipelineOptions(const Dictionary& d) {
  PipelineOptions o;
  o.camera_height_m = d.GetDictionary("camera").GetDouble("height_m", {0.01, 100.0});
  o.xh_map = ReadXhMap(d.GetDictionary("xh_map"));

  if (const auto roll = d.GetOptionalDictionary("roll_compensation")) {
    o.roll.enabled = roll->GetBool("enabled", o.roll.enabled);
    o.roll.deadband_rad = roll->GetDouble("deadband_rad", o.roll.deadband_rad, {0.0, 0.5});
  }

  if (const auto f = d.GetOptionalDictionary("floor_roll")) {
    FloorRollOptions& r = o.floor_roll;
    r.enabled = f->GetBool("enabled", r.enabled);
    r.column_step = f->GetInt("column_step", r.column_step, {1, 64});
    r.row_step = f->GetInt("row_step", r.row_step, {1, 64});
    r.window_rows = f->GetDouble("window_rows", r.window_rows, {1.0, 1000.0});
    r.min_inliers = f->GetInt("min_inliers", r.min_inliers, Range<int>::AtLeast(3));
    r.max_rms_rows = f->GetDouble("max_rms_rows", r.max_rms_rows, {0.01, 100.0});
    r.max_residual_rad = f->GetDouble("max_residual_rad", r.max_residual_rad, {0.001, 0.45});
  }

  const Dictionary floor = d.GetDictionary("floor");
  const std::string mode = floor.GetChoice("mode", {"calibrated", "profile", "online", "none"});
  o.floor_mode = mode == "calibrated" ? FloorMode::kCalibrated
                 : mode == "profile"  ? FloorMode::kProfile
                 : mode == "online"   ? FloorMode::kOnline
                                      : FloorMode::kNone;
  o.pitch_compensation = floor.GetBool("pitch_compensation", o.pitch_compensation);
  if (o.floor_mode == FloorMode::kCalibrated || o.floor_mode == FloorMode::kProfile) {
    std::string file = floor.GetString("calibration_file");
    if (file.empty()) throw floor.Error("calibration_file", "must name a file");
    if (file[0] != '/') file = Directory(d.source()) + file;
    try {
      o.calibration = LoadFloorCalibration(file);
    } catch (const ConfigError& e) {
      throw floor.Error("calibration_file", e.what());
    }
  } else if (floor.Has("calibration_file")) {
    // Allowed for switching modes; the roll reference is then level.
    floor.GetString("calibration_file");
  }
  if (const auto online = floor.GetOptionalDictionary("online")) o.online = ReadOnline(*online);
  if (const auto profile = floor.GetOptionalDictionary("profile")) {
    o.profile = ReadProfile(*profile);
  }

  const Dictionary band = d.GetDictionary("height_band");
  o.height_band.top_fraction = band.GetDouble("top_fraction", {0.0, 0.95});
  o.height_band.metric_enabled = band.GetBool("metric");
  o.height_band.min_height_m = band.GetDouble("min_height_m", {-10.0, 100.0});
  o.height_band.max_height_m = band.GetDouble("max_height_m", {-10.0, 100.0});
  if (o.height_band.min_height_m >= o.height_band.max_height_m) {
    throw band.Error("min_height_m", "must be below max_height_m");
  }

  const Dictionary evidence = d.GetDictionary("evidence");
  o.evidence.occupied_min_count = evidence.GetInt("occupied_min_count", Range<int>::AtLeast(1));
  o.evidence.occupied_min_area_m2 = evidence.GetDouble("occupied_min_area_m2", {0.0, 100.0});
  o.evidence.saturation_area_m2 = evidence.GetDouble("saturation_area_m2", {0.0, 100.0});
  o.evidence.free_min_floor_pixels = evidence.GetInt(
      "free_min_floor_pixels", o.evidence.free_min_floor_pixels, Range<int>::AtLeast(0));
  o.evidence.pool_in_grid_cells =
      evidence.GetBool("pool_in_grid_cells", o.evidence.pool_in_grid_cells);
  if (o.evidence.saturation_area_m2 <= o.evidence.occupied_min_area_m2) {
    throw evidence.Error("saturation_area_m2", "must be above occupied_min_area_m2");
  }
  o.depth_fold.window_sigmas =
      evidence.GetDouble("depth_fold_sigmas", o.depth_fold.window_sigmas, {0.0, 10.0});
  o.depth_fold.ratio = evidence.GetDouble("depth_fold_ratio", o.depth_fold.ratio, {1e-6, 1.0});
  o.evidence.cell_values =
      evidence.GetChoice("cell_values", "trinary", {"trinary", "graded"}) == "graded"
          ? CellValues::kGraded
          : CellValues::kTrinary;

  const Dictionary grid = d.GetDictionary("grid");
  o.grid.resolution_m = grid.GetDouble("resolution_m", {0.001, 100.0});
  o.grid.width_cells = grid.GetInt("width_cells", {1, 10000});
  o.grid.height_cells = grid.GetInt("height_cells", {1, 10000});
  o.grid.origin_x_m = grid.GetDouble("origin_x_m", {-1e4, 1e4});
  o.grid.origin_y_m = grid.GetDouble("origin_y_m", {-1e4, 1e4});

  if (const auto x = d.GetOptionalDictionary("extraction")) {
    o.extraction.min_detection_pixels = x->GetInt(
        "min_detection_pixels", o.extraction.min_detection_pixels, Range<int>::AtLeast(1));
    o.extraction.eight_connected = x->GetBool("eight_connected", o.extraction.eight_connected);
  }

  try {
    ValidatePipelineOptions(o);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(d.source() + ": " + e.what());
  }
  return o;
}

PipelineOptions LoadPipelineOptions(const std::string& path) {
  const Dictionary d = Dictionary::LoadFile(path);
  PipelineOptions o = CreatePipelineOptions(d);
  d.CheckAllKeysUsed();
  return o;
}

FloorCalibration LoadFloorCalibration(const std::string& path) {
  const Dictionary d = Dictionary::LoadFile(path);
  FloorCalibration c = ReadCalibration(d);
  d.CheckAllKeysUsed();
  return c;
}

std::string FloorCalibrationYaml(const FloorCalibration& c) {
  std::ostringstream s;
  s << "# Floor band of the XH-map obstacle pipeline, measured on frames of an\n"
       "# empty floor: v_floor(d) = base_row_px + increment_rows_per_px *\n"
       "# (d - reference_disparity_px); floor pixels lie within spread_rows of it.\n"
       "floor_band:\n"
    << "  reference_disparity_px: " << Number(c.band.reference_disparity_px) << "\n"
    << "  base_row_px: " << Number(c.band.base_row_px) << "\n"
    << "  increment_rows_per_px: " << Number(c.band.increment_rows_per_px) << "\n"
    << "  spread_rows: " << Number(c.band.spread_rows) << "\n"
    << "# Tilt of the camera during calibration (roll + = left side up, pitch + = nose down).\n"
       "tilt:\n"
    << "  roll_rad: " << Number(c.roll_rad) << "\n"
    << "  pitch_rad: " << Number(c.pitch_rad) << "\n"
    << "camera:\n"
    << "  focal_px: " << Number(c.geometry.focal_px) << "\n"
    << "  baseline_m: " << Number(c.geometry.baseline_m) << "\n"
    << "  cx_px: " << Number(c.geometry.cx_px) << "\n"
    << "  cy_px: " << Number(c.geometry.cy_px) << "\n"
    << "  width: " << c.image_width << "\n"
    << "  height: " << c.image_height << "\n"
    << "quality:\n"
    << "  frames: " << c.frames << "\n"
    << "  levels_used: " << c.levels_used << "\n"
    << "  inlier_levels: " << c.inlier_levels << "\n"
    << "  inlier_fraction: " << Number(c.inlier_fraction) << "\n"
    << "  rms_residual_rows: " << Number(c.rms_residual_rows) << "\n"
    << "  floor_pixel_fraction: " << Number(c.floor_pixel_fraction) << "\n"
    << "  # roll of the camera relative to the floor found in the frames (0: not estimated)\n"
    << "  estimated_roll_rad: " << Number(c.estimated_roll_rad) << "\n";
  return s.str();
}

void SaveFloorCalibration(const std::string& path, const FloorCalibration& c) {
  std::ofstream out(path);
  out << FloorCalibrationYaml(c);
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write the floor calibration");
}

}  // namespace xhmap::xh
