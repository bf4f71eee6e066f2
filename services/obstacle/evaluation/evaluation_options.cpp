#include "services/obstacle/evaluation/evaluation_options.h"

#include <limits>
#include <stdexcept>

namespace xhmap::evaluation {
namespace {

using config::Dictionary;
using config::Range;

Range<double> Positive() { return {1e-12, std::numeric_limits<double>::max()}; }

}  // namespace

EvaluationOptions CreateEvaluationOptions(const Dictionary& d) {
  EvaluationOptions o;
  const Dictionary camera = d.GetDictionary("camera");
  o.camera.focal_px = camera.GetDouble("focal_px", Positive());
  o.camera.baseline_m = camera.GetDouble("baseline_m", Positive());
  o.camera.cx_px = camera.GetDouble("cx_px", {-1e5, 1e5});
  o.camera.cy_px = camera.GetDouble("cy_px", {-1e5, 1e5});
  o.tilt.pitch_rad = camera.GetDouble("pitch_rad", {-0.5, 0.5});

  const Dictionary reference = d.GetDictionary("reference");
  o.min_points = reference.GetInt("min_points", Range<int>::AtLeast(1));
  o.tolerance_cells = reference.GetInt("tolerance_cells", {0, 10});
  o.range_edges_m = reference.GetDoubleList("range_edges_m", 0, {0.0, 1e4});
  try {
    EvaluationOptions edges;
    edges.range_edges_m = o.range_edges_m;
    ValidateEvaluationOptions(edges);
  } catch (const std::invalid_argument&) {
    throw reference.Error("range_edges_m", "expected two or more increasing distances");
  }

  const Dictionary floor = d.GetDictionary("floor");
  o.floor_from_frame = floor.GetBool("from_frame");
  xh::CalibrationOptions& f = o.floor;
  f.min_disparity_px = floor.GetDouble("min_disparity_px", f.min_disparity_px, Positive());
  f.max_disparity_px = floor.GetDouble("max_disparity_px", f.max_disparity_px, Positive());
  f.level_width_px = floor.GetDouble("level_width_px", f.level_width_px, Positive());
  f.min_level_pixels = floor.GetInt("min_level_pixels", f.min_level_pixels, Range<int>::AtLeast(1));
  f.inlier_threshold_rows =
      floor.GetDouble("inlier_threshold_rows", f.inlier_threshold_rows, Positive());
  f.spread_quantile = floor.GetDouble("spread_quantile", f.spread_quantile, {0.0, 1.0});
  f.max_spread_rows = floor.GetDouble("max_spread_rows", f.max_spread_rows, Positive());
  f.estimate_roll = floor.GetBool("estimate_roll", f.estimate_roll);
  try {
    xh::ValidateCalibrationOptions(f);
  } catch (const std::invalid_argument& e) {
    throw floor.Error("min_disparity_px", e.what());
  }

  const Dictionary plane = d.GetDictionary("plane");
  o.plane.inlier_distance_m = plane.GetDouble("inlier_distance_m", Positive());
  o.plane.max_depth_m = plane.GetDouble("max_depth_m", Positive());
  o.plane.iterations = plane.GetInt("iterations", {1, 100000});
  o.plane.seed = static_cast<std::uint32_t>(plane.GetInt("seed", 1, Range<int>::AtLeast(0)));
  return o;
}

EvaluationOptions LoadEvaluationOptions(const std::string& path) {
  const Dictionary d = Dictionary::LoadFile(path);
  EvaluationOptions o = CreateEvaluationOptions(d);
  d.CheckAllKeysUsed();
  return o;
}

}  // namespace xhmap::evaluation
