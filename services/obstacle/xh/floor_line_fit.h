#ifndef XHMAP_XH_FLOOR_LINE_FIT_H_
#define XHMAP_XH_FLOOR_LINE_FIT_H_

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "services/obstacle/xh/v_disparity.h"

namespace xhmap::xh {

struct LineFit {
  bool ok = false;
  double reference_disparity_px = 0.0;
  double base_row_px = 0.0;  // row at the reference disparity
  double increment_rows_per_px = 0.0;
  int inliers = 0;
  double rms_residual_rows = 0.0;
};

// Robust fit of v = base + increment (d - reference) to level points.
// Every pair of points proposes a line (exhaustive RANSAC: with at most a few
// hundred levels this is cheap and deterministic); the line with most
// points within 'threshold_rows' wins (ties: smaller residual sum), then it
// is refined by least squares on its inliers until the inlier set settles.
// Walls and clutter give peaks off the floor line; they are outvoted
// instead of pulling a least-squares fit, and a robust M-estimator would
// still need a good start that RANSAC provides. Marks 'inlier' in points.
// Slopes outside [min_increment, max_increment] are never proposed.
LineFit FitFloorLine(std::vector<LevelPoint>& points, double reference_disparity_px,
                     double threshold_rows, double min_increment, double max_increment);

// The options floor calibration and the online ground stage share, by
// name: disparity levels of level_width_px from min_disparity_px (also the
// fit's reference) to max_disparity_px, min_level_pixels per level, and the
// fit's inlier_threshold_rows, slope limits, min_inlier_levels and
// min_inlier_fraction.

// FitFloorLine with the options' reference, threshold and slope limits.
template <typename LevelFitOptions>
LineFit FitFloorLine(std::vector<LevelPoint>& points, const LevelFitOptions& o) {
  return FitFloorLine(points, o.min_disparity_px, o.inlier_threshold_rows,
                      o.min_increment_rows_per_px, o.max_increment_rows_per_px);
}

// Throws std::invalid_argument, its message starting with 'who', for the
// first unusable shared option; at most 'max_levels' levels.
template <typename LevelFitOptions>
void ValidateLevelFitOptions(const LevelFitOptions& o, const std::string& who, int max_levels) {
  auto require = [&who](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(who + ": " + what);
  };
  require(std::isfinite(o.level_width_px) && o.level_width_px > 0.0, "level_width_px must be > 0");
  require(std::isfinite(o.min_disparity_px) && o.min_disparity_px - 0.5 * o.level_width_px > 0.0,
          "min_disparity_px must exceed level_width_px / 2");
  require(std::isfinite(o.max_disparity_px) && o.max_disparity_px > o.min_disparity_px,
          "max_disparity_px must be above min_disparity_px");
  require(VDisparity::LevelCount(o.min_disparity_px, o.max_disparity_px, o.level_width_px) <=
              max_levels,
          ("at most " + std::to_string(max_levels) + " levels").c_str());
  require(o.min_level_pixels >= 1, "min_level_pixels must be at least 1");
  require(o.inlier_threshold_rows > 0.0, "inlier_threshold_rows must be > 0");
  require(o.min_increment_rows_per_px > 0.0 &&
              o.max_increment_rows_per_px > o.min_increment_rows_per_px,
          "need 0 < min_increment_rows_per_px < max_increment_rows_per_px");
  require(o.min_inlier_levels >= 2, "min_inlier_levels must be at least 2");
  require(o.min_inlier_fraction >= 0.0 && o.min_inlier_fraction <= 1.0,
          "min_inlier_fraction must be in [0, 1]");
}

}  // namespace xhmap::xh

#endif  // XHMAP_XH_FLOOR_LINE_FIT_H_
