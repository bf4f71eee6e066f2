#include "services/obstacle/xh/floor_calibration.h"

#include "services/obstacle/xh/roll_compensation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace xhmap::xh {
namespace {

constexpr int kSubLevels = 9;           // fine bins per level (odd)
constexpr double kResidualStep = 0.05;  // [rows] residual histogram resolution
constexpr int kMaxPeakHalfWidth = 40;   // [rows]
constexpr double kPeakFraction = 0.25;  // of the peak's smoothed count
constexpr int kMaxRefinements = 8;

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

int LevelCount(double min, double max, double width) {
  return static_cast<int>(std::lround((max - min) / width)) + 1;
}

struct Line {
  double base = 0.0;
  double increment = 0.0;
  double reference = 0.0;
  double At(double d) const { return base + increment * (d - reference); }
};

// Marks inliers of 'line'; returns their count and residual sum.
int MarkInliers(std::vector<LevelPoint>& points, const Line& line, double threshold,
                double& residual_sum) {
  int n = 0;
  residual_sum = 0.0;
  for (LevelPoint& p : points) {
    const double r = std::abs(p.row_px - line.At(p.disparity_px));
    p.inlier = r <= threshold;
    if (p.inlier) {
      ++n;
      residual_sum += r;
    }
  }
  return n;
}

// Least squares v = base + increment (d - reference) over the inliers.
bool RefitInliers(const std::vector<LevelPoint>& points, Line& line) {
  double n = 0.0, sx = 0.0, sy = 0.0;
  for (const LevelPoint& p : points) {
    if (!p.inlier) continue;
    n += 1.0;
    sx += p.disparity_px - line.reference;
    sy += p.row_px;
  }
  if (n < 2.0) return false;
  const double mx = sx / n;
  const double my = sy / n;
  double sxx = 0.0, sxy = 0.0;
  for (const LevelPoint& p : points) {
    if (!p.inlier) continue;
    const double x = p.disparity_px - line.reference - mx;
    sxx += x * x;
    sxy += x * (p.row_px - my);
  }
  if (!(sxx > 1e-12)) return false;
  line.increment = sxy / sxx;
  line.base = my - line.increment * mx;
  return true;
}

}  // namespace

void ValidateCalibrationOptions(const CalibrationOptions& o) {
  Require(std::isfinite(o.level_width_px) && o.level_width_px > 0.0,
          "calibration: level_width_px must be > 0");
  Require(std::isfinite(o.min_disparity_px) && o.min_disparity_px - 0.5 * o.level_width_px > 0.0,
          "calibration: min_disparity_px must exceed level_width_px / 2");
  Require(std::isfinite(o.max_disparity_px) && o.max_disparity_px > o.min_disparity_px,
          "calibration: max_disparity_px must be above min_disparity_px");
  Require(LevelCount(o.min_disparity_px, o.max_disparity_px, o.level_width_px) <= 1024,
          "calibration: at most 1024 levels");
  Require(o.min_level_pixels >= 1, "calibration: min_level_pixels must be at least 1");
  Require(o.inlier_threshold_rows > 0.0, "calibration: inlier_threshold_rows must be > 0");
  Require(o.min_increment_rows_per_px > 0.0 &&
              o.max_increment_rows_per_px > o.min_increment_rows_per_px,
          "calibration: need 0 < min_increment_rows_per_px < max_increment_rows_per_px");
  Require(o.min_inlier_levels >= 2, "calibration: min_inlier_levels must be at least 2");
  Require(o.min_inlier_fraction >= 0.0 && o.min_inlier_fraction <= 1.0,
          "calibration: min_inlier_fraction must be in [0, 1]");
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

LineFit FitFloorLine(std::vector<LevelPoint>& points, double reference_disparity_px,
                     double threshold_rows, double min_increment, double max_increment) {
  LineFit fit;
  fit.reference_disparity_px = reference_disparity_px;
  const std::size_t n = points.size();
  int best_count = 0;
  double best_residual = std::numeric_limits<double>::infinity();
  Line best;
  best.reference = reference_disparity_px;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dd = points[j].disparity_px - points[i].disparity_px;
      if (std::abs(dd) < 1e-9) continue;
      Line line;
      line.reference = reference_disparity_px;
      line.increment = (points[j].row_px - points[i].row_px) / dd;
      if (!(line.increment >= min_increment && line.increment <= max_increment)) continue;
      line.base =
          points[i].row_px + line.increment * (reference_disparity_px - points[i].disparity_px);
      double residual = 0.0;
      const int count = MarkInliers(points, line, threshold_rows, residual);
      if (count > best_count || (count == best_count && residual < best_residual)) {
        best_count = count;
        best_residual = residual;
        best = line;
      }
    }
  }
  if (best_count < 2) {
    for (LevelPoint& p : points) p.inlier = false;
    return fit;
  }
  double residual = 0.0;
  int count = MarkInliers(points, best, threshold_rows, residual);
  for (int k = 0; k < kMaxRefinements; ++k) {
    Line refined = best;
    if (!RefitInliers(points, refined)) break;
    if (!(refined.increment >= min_increment && refined.increment <= max_increment)) break;
    int changed = 0;
    for (const LevelPoint& p : points) {
      changed += (std::abs(p.row_px - refined.At(p.disparity_px)) <= threshold_rows) != p.inlier;
    }
    best = refined;
    count = MarkInliers(points, best, threshold_rows, residual);
    if (changed == 0) break;
  }
  if (count < 2) return fit;
  double sq = 0.0;
  for (const LevelPoint& p : points) {
    if (!p.inlier) continue;
    const double r = p.row_px - best.At(p.disparity_px);
    sq += r * r;
  }
  fit.ok = true;
  fit.base_row_px = best.base;
  fit.increment_rows_per_px = best.increment;
  fit.inliers = count;
  fit.rms_residual_rows = std::sqrt(sq / count);
  return fit;
}

VDisparity::VDisparity(double min_disparity_px, double max_disparity_px, double level_width_px,
                       int sub_levels, int rows)
    : min_(min_disparity_px),
      width_(level_width_px),
      levels_(LevelCount(min_disparity_px, max_disparity_px, level_width_px)),
      sub_(sub_levels),
      rows_(rows) {
  Require(sub_levels >= 1 && sub_levels % 2 == 1, "VDisparity: sub_levels must be odd");
  Require(rows >= 1, "VDisparity: rows must be >= 1");
  lo_ = min_ - 0.5 * width_;
  fine_width_ = width_ / sub_;
  lo_f_ = static_cast<float>(lo_);
  inv_fine_width_f_ = static_cast<float>(1.0 / fine_width_);
  fine_.assign(static_cast<std::size_t>(levels_) * sub_ * rows_, 0);
  level_.assign(static_cast<std::size_t>(rows_), 0);
  smooth_.assign(static_cast<std::size_t>(rows_), 0.0);
}

void VDisparity::Clear() { std::fill(fine_.begin(), fine_.end(), 0u); }

void VDisparity::Add(const cv::Mat& disparity, int column_step) {
  Require(disparity.type() == CV_32FC1 || disparity.type() == CV_8UC1,
          "VDisparity: disparity must be CV_32FC1 or CV_8UC1");
  Require(disparity.rows == rows_, "VDisparity: frame has the wrong number of rows");
  const int fine_bins = levels_ * sub_;
  const int step = std::max(1, column_step);
  for (int v = 0; v < disparity.rows; ++v) {
    for (int u = 0; u < disparity.cols; u += step) {
      const float d = disparity.type() == CV_32FC1
                          ? disparity.ptr<float>(v)[u]
                          : static_cast<float>(disparity.ptr<std::uint8_t>(v)[u]);
      const float t = (d - lo_f_) * inv_fine_width_f_;
      if (!(d > 0.0f && t >= 0.0f && t < static_cast<float>(fine_bins))) continue;
      const int fine = std::min(fine_bins - 1, static_cast<int>(t));
      ++fine_[static_cast<std::size_t>(fine) * rows_ + v];
    }
  }
}

void VDisparity::Peaks(double min_pixels, std::vector<LevelPoint>& out) const {
  out.clear();
  std::vector<std::uint32_t>& r = level_;
  for (int level = 0; level < levels_; ++level) {
    std::fill(r.begin(), r.end(), 0u);
    for (int s = 0; s < sub_; ++s) {
      const std::uint32_t* f = fine_.data() + static_cast<std::size_t>(level * sub_ + s) * rows_;
      for (int v = 0; v < rows_; ++v) r[v] += f[v];
    }
    int peak = -1;
    double peak_value = 0.0;
    for (int v = 0; v < rows_; ++v) {
      const double s = r[v] + (v > 0 ? r[v - 1] : 0u) + (v + 1 < rows_ ? r[v + 1] : 0u);
      smooth_[v] = s;
      if (s > peak_value) {
        peak_value = s;
        peak = v;
      }
    }
    if (peak < 0) continue;
    const double threshold = kPeakFraction * peak_value;
    int v0 = peak;
    int v1 = peak;
    while (v0 > 0 && peak - (v0 - 1) <= kMaxPeakHalfWidth && smooth_[v0 - 1] >= threshold) --v0;
    while (v1 + 1 < rows_ && (v1 + 1) - peak <= kMaxPeakHalfWidth && smooth_[v1 + 1] >= threshold) {
      ++v1;
    }
    double mass = 0.0, row_sum = 0.0, disparity_sum = 0.0;
    for (int s = 0; s < sub_; ++s) {
      const int fine = level * sub_ + s;
      const std::uint32_t* f = fine_.data() + static_cast<std::size_t>(fine) * rows_;
      const double centre = FineCentre(fine);
      for (int v = v0; v <= v1; ++v) {
        mass += f[v];
        row_sum += static_cast<double>(f[v]) * v;
        disparity_sum += static_cast<double>(f[v]) * centre;
      }
    }
    if (mass < min_pixels || mass <= 0.0) continue;
    LevelPoint p;
    p.disparity_px = disparity_sum / mass;
    p.row_px = row_sum / mass;
    p.pixels = mass;
    out.push_back(p);
  }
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
    const LineFit fit = FitFloorLine(points, o.min_disparity_px, o.inlier_threshold_rows,
                                     o.min_increment_rows_per_px, o.max_increment_rows_per_px);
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

CalibrationResult FloorCalibrator::Finish(const FrameGeometry& geometry, const Tilt& tilt) const {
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

CalibrationResult FloorCalibrator::Fit(const VDisparity& vdisparity, const FrameGeometry& geometry,
                                       const Tilt& tilt) const {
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
  const LineFit fit = FitFloorLine(result.points, o.min_disparity_px, o.inlier_threshold_rows,
                                   o.min_increment_rows_per_px, o.max_increment_rows_per_px);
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
  Line line;
  line.base = fit.base_row_px;
  line.increment = fit.increment_rows_per_px;
  line.reference = fit.reference_disparity_px;

  // Spread: a quantile of the floor pixels' distance from the line, taken
  // over the inlier levels within a window around the line.
  const VDisparity& vd = vdisparity;
  const double window =
      std::max({10.0, 4.0 * o.inlier_threshold_rows, 4.0 * fit.rms_residual_rows}) +
      line.increment * o.level_width_px / kSubLevels;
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
      const double centre_row = line.At(vd.FineCentre(fine));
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
  cal.band.reference_disparity_px = line.reference;
  cal.band.base_row_px = line.base;
  cal.band.increment_rows_per_px = line.increment;
  cal.band.spread_rows =
      std::clamp(quantile + o.spread_margin_rows, o.min_spread_rows, o.max_spread_rows);

  // Fraction of all binned pixels the band covers.
  double all = 0.0, on_floor = 0.0;
  for (int fine = 0; fine < vd.fine_bins(); ++fine) {
    const double centre_row = line.At(vd.FineCentre(fine));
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

void ValidateOnlineGroundOptions(const OnlineGroundOptions& o) {
  Require(std::isfinite(o.level_width_px) && o.level_width_px > 0.0,
          "online ground: level_width_px must be > 0");
  Require(o.min_disparity_px - 0.5 * o.level_width_px > 0.0,
          "online ground: min_disparity_px must exceed level_width_px / 2");
  Require(o.max_disparity_px > o.min_disparity_px,
          "online ground: max_disparity_px must be above min_disparity_px");
  Require(LevelCount(o.min_disparity_px, o.max_disparity_px, o.level_width_px) <= 256,
          "online ground: at most 256 levels");
  Require(o.column_step >= 1, "online ground: column_step must be at least 1");
  Require(o.min_level_pixels >= 1, "online ground: min_level_pixels must be at least 1");
  Require(o.inlier_threshold_rows > 0.0, "online ground: inlier_threshold_rows must be > 0");
  Require(o.min_increment_rows_per_px > 0.0 &&
              o.max_increment_rows_per_px > o.min_increment_rows_per_px,
          "online ground: need 0 < min_increment_rows_per_px < max_increment_rows_per_px");
  Require(o.min_inlier_levels >= 2, "online ground: min_inlier_levels must be at least 2");
  Require(o.min_inlier_fraction >= 0.0 && o.min_inlier_fraction <= 1.0,
          "online ground: min_inlier_fraction must be in [0, 1]");
  Require(o.spread_rows >= 0.0, "online ground: spread_rows must be >= 0");
}

OnlineGroundEstimator::OnlineGroundEstimator(const OnlineGroundOptions& options)
    : options_(options) {
  ValidateOnlineGroundOptions(options_);
}

bool OnlineGroundEstimator::Estimate(const cv::Mat& disparity, FloorBand& band) {
  const OnlineGroundOptions& o = options_;
  if (vdisparity_.rows() != disparity.rows) {
    vdisparity_ =
        VDisparity(o.min_disparity_px, o.max_disparity_px, o.level_width_px, 1, disparity.rows);
    points_.reserve(static_cast<std::size_t>(vdisparity_.levels()));
  } else {
    vdisparity_.Clear();
  }
  vdisparity_.Add(disparity, o.column_step);
  vdisparity_.Peaks(o.min_level_pixels, points_);
  if (static_cast<int>(points_.size()) < o.min_inlier_levels) return false;
  const LineFit fit = FitFloorLine(points_, o.min_disparity_px, o.inlier_threshold_rows,
                                   o.min_increment_rows_per_px, o.max_increment_rows_per_px);
  if (!fit.ok || fit.inliers < o.min_inlier_levels ||
      fit.inliers < o.min_inlier_fraction * static_cast<double>(points_.size())) {
    return false;
  }
  band.reference_disparity_px = fit.reference_disparity_px;
  band.base_row_px = fit.base_row_px;
  band.increment_rows_per_px = fit.increment_rows_per_px;
  band.spread_rows = o.spread_rows;
  return true;
}

}  // namespace xhmap::xh
