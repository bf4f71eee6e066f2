#include "services/obstacle/xh/floor_roll.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace xhmap::xh {
namespace {

constexpr int kIterations = 6;
constexpr double kTukey = 4.685;  // Tukey's constant, in robust standard deviations
constexpr double kMadToSigma = 1.4826;
constexpr double kMinScaleRows = 1.5;  // [rows] the weights never get narrower
// The fitted floor slope b (disparity per row) must be within this factor
// of the band's: a wall or a ramp is no floor.
constexpr double kSlopeFactor = 2.0;
// The inliers' columns must spread over at least this fraction of the
// width (standard deviation of u'), else the u' gradient is not measured.
constexpr double kMinColumnSpreadFraction = 0.125;

bool Valid(float d) { return d > 0.0f && std::isfinite(d); }
bool Valid(std::uint8_t d) { return d > 0; }

struct Plane {
  double a = 0.0;  // [px / px] d per column
  double b = 0.0;  // [px / row] d per row
  double c = 0.0;  // [px] d at the principal point
};

// Solves the 3x3 symmetric system m x = r by Cramer's rule; false when it
// is (nearly) singular.
bool Solve3(const double m[3][3], const double r[3], double x[3]) {
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  const double scale = std::abs(m[0][0] * m[1][1] * m[2][2]);
  if (!(std::abs(det) > 1e-12 * scale) || !std::isfinite(det)) return false;
  for (int k = 0; k < 3; ++k) {
    double n[3][3];
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) n[i][j] = (j == k) ? r[i] : m[i][j];
    }
    x[k] = (n[0][0] * (n[1][1] * n[2][2] - n[1][2] * n[2][1]) -
            n[0][1] * (n[1][0] * n[2][2] - n[1][2] * n[2][0]) +
            n[0][2] * (n[1][0] * n[2][1] - n[1][1] * n[2][0])) /
           det;
  }
  return true;
}

}  // namespace

void ValidateFloorRollOptions(const FloorRollOptions& o) {
  if (o.column_step < 1 || o.column_step > 64) {
    throw std::invalid_argument("floor_roll: column_step must be in [1, 64]");
  }
  if (o.row_step < 1 || o.row_step > 64) {
    throw std::invalid_argument("floor_roll: row_step must be in [1, 64]");
  }
  if (!(std::isfinite(o.window_rows) && o.window_rows > 0.0)) {
    throw std::invalid_argument("floor_roll: window_rows must be > 0");
  }
  if (o.min_inliers < 3) throw std::invalid_argument("floor_roll: min_inliers must be >= 3");
  if (!(std::isfinite(o.max_rms_rows) && o.max_rms_rows > 0.0)) {
    throw std::invalid_argument("floor_roll: max_rms_rows must be > 0");
  }
  if (!(std::isfinite(o.max_residual_rad) && o.max_residual_rad > 0.0 &&
        o.max_residual_rad < 0.5)) {
    throw std::invalid_argument("floor_roll: max_residual_rad must be in (0, 0.5)");
  }
}

FloorRollEstimator::FloorRollEstimator(const FloorRollOptions& options) : options_(options) {
  ValidateFloorRollOptions(options_);
}

template <typename T>
void FloorRollEstimator::Collect(const cv::Mat& disparity, const FloorBand& floor,
                                 const ImageRotation& r, int first_row) {
  const int cs = options_.column_step;
  const int rs = options_.row_step;
  const double window = options_.window_rows;
  for (int v = rs / 2; v < disparity.rows; v += rs) {
    const T* row = disparity.ptr<T>(v);
    const double dv = v - r.cy_px;
    for (int u = cs / 2; u < disparity.cols; u += cs) {
      const T raw = row[u];
      if (!Valid(raw)) continue;
      const double du = u - r.cx_px;
      const double x = r.cos_a * du - r.sin_a * dv;  // u' - cx
      const double y = r.sin_a * du + r.cos_a * dv;  // v' - cy
      const double vc = r.cy_px + y;
      if (vc < first_row) continue;
      const double d = static_cast<double>(raw);
      if (std::abs(vc - FloorRow(floor, d)) > window) continue;
      samples_.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(d)});
    }
  }
}

FloorRollEstimate FloorRollEstimator::Estimate(const cv::Mat& disparity, const FloorBand& floor,
                                               const ImageRotation& rotation, int first_row) {
  FloorRollEstimate e;
  // Room for every sample of the grid: no allocation after the first frame.
  const std::size_t grid = static_cast<std::size_t>(
      ((disparity.rows + options_.row_step - 1) / options_.row_step) *
      ((disparity.cols + options_.column_step - 1) / options_.column_step));
  samples_.reserve(grid);
  residuals_.reserve(grid);
  scratch_.reserve(grid);
  samples_.clear();
  if (disparity.type() == CV_32FC1) {
    Collect<float>(disparity, floor, rotation, first_row);
  } else if (disparity.type() == CV_8UC1) {
    Collect<std::uint8_t>(disparity, floor, rotation, first_row);
  } else {
    return e;
  }
  const int n = static_cast<int>(samples_.size());
  e.candidates = n;
  if (n < options_.min_inliers) return e;
  residuals_.resize(samples_.size());

  // Seed: the band itself, d = ref + (v' - base) / increment.
  Plane p;
  p.b = 1.0 / floor.increment_rows_per_px;
  p.c = floor.reference_disparity_px + (rotation.cy_px - floor.base_row_px) * p.b;
  double scale = options_.window_rows;
  for (int it = 0; it < kIterations; ++it) {
    // Row residuals of the current plane: how far a sample is above or
    // below the plane's row for its disparity.
    scratch_.clear();
    for (int i = 0; i < n; ++i) {
      const Sample& s = samples_[i];
      const float r = static_cast<float>((s.d - (p.a * s.x + p.b * s.y + p.c)) / p.b);
      residuals_[i] = r;
      if (std::abs(r) < scale) scratch_.push_back(std::abs(r));
    }
    if (it > 0) {
      if (scratch_.size() < 3) return e;
      const auto mid = scratch_.begin() + static_cast<std::ptrdiff_t>(scratch_.size() / 2);
      std::nth_element(scratch_.begin(), mid, scratch_.end());
      scale = std::clamp(kTukey * kMadToSigma * static_cast<double>(*mid), kMinScaleRows, scale);
    }
    double m[3][3] = {};
    double rhs[3] = {};
    for (int i = 0; i < n; ++i) {
      const double t = residuals_[i] / scale;
      if (std::abs(t) >= 1.0) continue;
      const double w = (1.0 - t * t) * (1.0 - t * t);
      const Sample& s = samples_[i];
      const double x = s.x, y = s.y, d = s.d;
      m[0][0] += w * x * x;
      m[0][1] += w * x * y;
      m[0][2] += w * x;
      m[1][1] += w * y * y;
      m[1][2] += w * y;
      m[2][2] += w;
      rhs[0] += w * x * d;
      rhs[1] += w * y * d;
      rhs[2] += w * d;
    }
    m[1][0] = m[0][1];
    m[2][0] = m[0][2];
    m[2][1] = m[1][2];
    double solution[3];
    if (!Solve3(m, rhs, solution)) return e;
    p = Plane{solution[0], solution[1], solution[2]};
    if (!(p.b > 0.0)) return e;
  }

  // The inliers of the final plane and their spread.
  double sum_r2 = 0.0, sum_x = 0.0, sum_x2 = 0.0;
  int inliers = 0;
  for (int i = 0; i < n; ++i) {
    const Sample& s = samples_[i];
    const double r = (s.d - (p.a * s.x + p.b * s.y + p.c)) / p.b;
    if (std::abs(r) >= scale) continue;
    ++inliers;
    sum_r2 += r * r;
    sum_x += s.x;
    sum_x2 += static_cast<double>(s.x) * s.x;
  }
  e.inliers = inliers;
  if (inliers < options_.min_inliers) return e;
  e.rms_rows = std::sqrt(sum_r2 / inliers);
  e.residual_rad = std::atan2(p.a, p.b);
  const double mean_x = sum_x / inliers;
  const double column_spread = std::sqrt(std::max(0.0, sum_x2 / inliers - mean_x * mean_x));
  const double band_slope = 1.0 / floor.increment_rows_per_px;
  e.ok = e.rms_rows <= options_.max_rms_rows &&
         std::abs(e.residual_rad) <= options_.max_residual_rad &&
         p.b * kSlopeFactor >= band_slope && p.b <= kSlopeFactor * band_slope &&
         column_spread >= kMinColumnSpreadFraction * disparity.cols;
  return e;
}

}  // namespace xhmap::xh
