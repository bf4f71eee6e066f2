#include "services/obstacle/xh/floor_calibration.h"

#include "services/obstacle/xh/roll_compensation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace xhmap::xh {
namespace {

constexpr int kSubLevels = 9;           // fine bins per level (odd)
constexpr double kResidualStep = 0.05;  // [rows] residual histogram resolution

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

void ValidateCalibrationOptions(const CalibrationOptions& o) {
  ValidateLevelFitOptions(o, "calibration", 1024);
  Require(o.min_floor_pixel_fraction >= 0.0 && o.min_floor_pixel_fraction <= 1.0,
          "calibration: min_floor_pixel_fraction must be in [0, 1]");
  Require(o.spread_quantile > 0.0 && o.spread_quantile <= 1.0,
          "calibration: spread_quantile must be in (0, 1]");
  Require(o.spread_margin_rows >= 0.0, "calibration: spread_margin_rows must be >= 0");
  Require(o.min_spread_rows >= 0.0 && o.max_spread_rows >= o.min_spread_rows,
          "calibration: need 0 <= min_spread_rows <= max_spread_rows");
  Require(!o.estimate_roll || (o.roll_strips >= 2 && o.roll_strips <= 64),
          "calibration: roll_strips must be in [2, 64]");
}

FloorCalibrator::FloorCalibrator(const CalibrationOptions& options) : options_(options) {
  ValidateCalibrationOptions(options_);
}

void FloorCalibrator::AddFrame(const cv::Mat& disparity) {
  Require(disparity.type() == CV_32FC1 || disparity.type() == CV_8UC1,
          "calibration: disparity must be CV_32FC1 or CV_8UC1");
  if (frames_ == 0) {
    width_ = disparity.cols;
    height_ = disparity.rows;
    vdisparity_ = VDisparity(options_.min_disparity_px, options_.max_disparity_px,
                             options_.level_width_px, kSubLevels, height_);
  } else if (disparity.cols != width_ || disparity.rows != height_) {
    throw std::invalid_argument("calibration: frame size " + std::to_string(disparity.cols) + "x" +
                                std::to_string(disparity.rows) +
                                " differs from the first frame's " + std::to_string(width_) + "x" +
                                std::to_string(height_));
  }
  vdisparity_.Add(disparity);
  if (options_.estimate_roll) kept_frames_.push_back(disparity.clone());
  ++frames_;
}

bool FloorCalibrator::EstimateRoll(double& roll_rad, std::string& why) const {
  const CalibrationOptions& o = options_;
  const int strips = o.roll_strips;
  // Per strip: the floor line, and the disparities of its inlier levels.
  std::vector<LineFit> fits;
  std::vector<double> centres;
  std::vector<double> disparities;
  std::vector<LevelPoint> points;
  for (int s = 0; s < strips; ++s) {
    const int u0 = s * width_ / strips;
    const int u1 = (s + 1) * width_ / strips;
    VDisparity strip(o.min_disparity_px, o.max_disparity_px, o.level_width_px, 1, height_);
    for (const cv::Mat& frame : kept_frames_) {
      strip.Add(frame(cv::Range::all(), cv::Range(u0, u1)));
    }
    strip.Peaks(static_cast<double>(o.min_level_pixels) * frames_ / strips, points);
    if (static_cast<int>(points.size()) < o.min_inlier_levels) continue;
    const LineFit fit = FitFloorLine(points, o);
    if (!fit.ok || fit.inliers < o.min_inlier_levels) continue;
    fits.push_back(fit);
    centres.push_back(0.5 * (u0 + u1 - 1));
    for (const LevelPoint& p : points) {
      if (p.inlier) disparities.push_back(p.disparity_px);
    }
  }
  if (fits.size() < 2) {
    why = "the floor line was found in fewer than 2 of " + std::to_string(strips) +
          " column strips, so the roll cannot be estimated";
    return false;
  }
  // Row of each strip's floor line at a disparity all of them saw, and the
  // slope of that row across the image: the median of pairwise slopes
  // (Theil-Sen), so that a strip blocked by a wall does not tilt it.
  std::nth_element(disparities.begin(), disparities.begin() + disparities.size() / 2,
                   disparities.end());
  const double d = disparities[disparities.size() / 2];
  std::vector<double> slopes;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    for (std::size_t j = i + 1; j < fits.size(); ++j) {
      const double vi =
          fits[i].base_row_px + fits[i].increment_rows_per_px * (d - o.min_disparity_px);
      const double vj =
          fits[j].base_row_px + fits[j].increment_rows_per_px * (d - o.min_disparity_px);
      slopes.push_back((vj - vi) / (centres[j] - centres[i]));
    }
  }
  std::nth_element(slopes.begin(), slopes.begin() + slopes.size() / 2, slopes.end());
  const double slope = slopes[slopes.size() / 2];
  // A camera rolled by r (left side up) sees the floor rise to the right:
  // dv/du = -tan(r).
  roll_rad = -std::atan(slope);
  return true;
}

CalibrationResult FloorCalibrator::Finish(const geometry::StereoIntrinsics& geometry,
                                          const geometry::RollPitch& tilt) const {
  if (!options_.estimate_roll || frames_ == 0) return Fit(vdisparity_, geometry, tilt);
  double roll = 0.0;
  std::string why;
  if (!EstimateRoll(roll, why)) {
    CalibrationResult result = Fit(vdisparity_, geometry, tilt);
    result.status = CalibrationStatus::kNoFloor;
    result.message = why;
    return result;
  }
  compensated_ = VDisparity(options_.min_disparity_px, options_.max_disparity_px,
                            options_.level_width_px, kSubLevels, height_);
  const ImageRotation rotation = RollCompensation(roll, 0.0, geometry.cx_px, geometry.cy_px);
  cv::Mat level;
  for (const cv::Mat& frame : kept_frames_) {
    CompensateRoll(frame, rotation, level);
    compensated_.Add(level);
  }
  CalibrationResult result = Fit(compensated_, geometry, tilt);
  result.calibration.estimated_roll_rad = roll;
  result.calibration.roll_rad = tilt.roll_rad - roll;
  return result;
}

CalibrationResult FloorCalibrator::Fit(const VDisparity& vdisparity,
                                       const geometry::StereoIntrinsics& geometry,
                                       const geometry::RollPitch& tilt) const {
  CalibrationResult result;
  FloorCalibration& cal = result.calibration;
  cal.geometry = geometry;
  cal.roll_rad = tilt.roll_rad;
  cal.pitch_rad = tilt.pitch_rad;
  cal.frames = frames_;
  cal.image_width = width_;
  cal.image_height = height_;
  if (frames_ == 0) {
    result.status = CalibrationStatus::kNoFrames;
    result.message = "no frames were given";
    return result;
  }
  const CalibrationOptions& o = options_;
  vdisparity.Peaks(static_cast<double>(o.min_level_pixels) * frames_, result.points);
  cal.levels_used = static_cast<int>(result.points.size());
  result.status = CalibrationStatus::kNoFloor;
  if (cal.levels_used < o.min_inlier_levels) {
    result.message = "only " + std::to_string(cal.levels_used) +
                     " disparity levels have enough pixels for a floor row (need " +
                     std::to_string(o.min_inlier_levels) + ")";
    return result;
  }
  const LineFit fit = FitFloorLine(result.points, o);
  cal.inlier_levels = fit.inliers;
  cal.inlier_fraction = static_cast<double>(fit.inliers) / cal.levels_used;
  cal.rms_residual_rows = fit.rms_residual_rows;
  if (!fit.ok || fit.inliers < o.min_inlier_levels) {
    result.message = "no line with a plausible floor slope through at least " +
                     std::to_string(o.min_inlier_levels) + " of the " +
                     std::to_string(cal.levels_used) + " level peaks";
    return result;
  }
  if (cal.inlier_fraction < o.min_inlier_fraction) {
    result.message = "only " + std::to_string(fit.inliers) + " of " +
                     std::to_string(cal.levels_used) +
                     " level peaks lie on one line; the frames do not look like a floor";
    return result;
  }
  FloorBand& band = cal.band;
  band.reference_disparity_px = fit.reference_disparity_px;
  band.base_row_px = fit.base_row_px;
  band.increment_rows_per_px = fit.increment_rows_per_px;

  // Spread: a quantile of the floor pixels' distance from the line, taken
  // over the inlier levels within a window around the line.
  const VDisparity& vd = vdisparity;
  const double window =
      std::max({10.0, 4.0 * o.inlier_threshold_rows, 4.0 * fit.rms_residual_rows}) +
      band.increment_rows_per_px * o.level_width_px / kSubLevels;
  const int residual_bins = static_cast<int>(std::ceil(window / kResidualStep)) + 1;
  std::vector<double> residuals(static_cast<std::size_t>(residual_bins), 0.0);
  double total = 0.0;
  for (int level = 0; level < vd.levels(); ++level) {
    // A level takes part when its peak is an inlier.
    bool inlier = false;
    for (const LevelPoint& p : result.points) {
      if (p.inlier && std::abs(p.disparity_px - vd.LevelCentre(level)) <= 0.5 * o.level_width_px) {
        inlier = true;
        break;
      }
    }
    if (!inlier) continue;
    for (int s = 0; s < vd.sub_levels(); ++s) {
      const int fine = level * vd.sub_levels() + s;
      const double centre_row = FloorRow(band, vd.FineCentre(fine));
      const int v0 = std::max(0, static_cast<int>(std::floor(centre_row - window)));
      const int v1 = std::min(vd.rows() - 1, static_cast<int>(std::ceil(centre_row + window)));
      for (int v = v0; v <= v1; ++v) {
        const std::uint32_t c = vd.Fine(fine, v);
        if (c == 0) continue;
        const double r = std::abs(v - centre_row);
        if (r > window) continue;
        residuals[std::min(residual_bins - 1, static_cast<int>(r / kResidualStep))] += c;
        total += c;
      }
    }
  }
  double quantile = 0.0;
  double seen = 0.0;
  for (int i = 0; i < residual_bins; ++i) {
    seen += residuals[i];
    if (seen >= o.spread_quantile * total) {
      quantile = (i + 1) * kResidualStep;
      break;
    }
  }
  band.spread_rows =
      std::clamp(quantile + o.spread_margin_rows, o.min_spread_rows, o.max_spread_rows);

  // Fraction of all binned pixels the band covers.
  double all = 0.0, on_floor = 0.0;
  for (int fine = 0; fine < vd.fine_bins(); ++fine) {
    const double centre_row = FloorRow(band, vd.FineCentre(fine));
    for (int v = 0; v < vd.rows(); ++v) {
      const std::uint32_t c = vd.Fine(fine, v);
      all += c;
      if (std::abs(v - centre_row) <= cal.band.spread_rows) on_floor += c;
    }
  }
  cal.floor_pixel_fraction = all > 0.0 ? on_floor / all : 0.0;
  if (cal.floor_pixel_fraction < o.min_floor_pixel_fraction) {
    result.message = "the fitted band covers only " +
                     std::to_string(100.0 * cal.floor_pixel_fraction) +
                     "% of the pixels; the frames do not look like a floor";
    return result;
  }
  result.status = CalibrationStatus::kOk;
  return result;
}

}  // namespace xhmap::xh
