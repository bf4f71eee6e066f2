#include "services/obstacle/xh/floor_roll.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace xhmap::xh {
namespace {

constexpr int kIterations = 4;
constexpr int kMedianBins = 64;   // the median residual is read from a histogram
constexpr double kTukey = 4.685;  // Tukey's constant, in robust standard deviations
constexpr double kMadToSigma = 1.4826;
constexpr double kMinScaleRows = 1.5;  // [rows] the weights never get narrower
// The fitted floor slope b (disparity per row) must be within this factor
// of the band's: a wall or a ramp is no floor.
constexpr double kSlopeFactor = 2.0;
// The inliers' columns must spread over at least this fraction of the
// width (standard deviation of u'), else the u' gradient is not measured.
constexpr double kMinColumnSpreadFraction = 0.125;

// The fit keeps kLanes independent float sums side by side (no one chain
// of additions to wait on) and adds each block of kBlock samples into
// double sums: float sums of 64 terms lose nothing the estimate needs.
// Residuals and their bins are computed for a block first, so that each
// of the loops is one the compiler vectorises.
constexpr int kLanes = 8;
constexpr int kBlock = 64;
constexpr int kSums = 9;  // xx xy x yy y w xd yd d, weighted
constexpr float kFarPx = 1e6f;

// Weighted sums of the normal equations of d = a x + b y + c over 'count'
// samples (a multiple of kLanes), with the Tukey weight of each sample's
// row residual under plane (pa, pb, pc) at scale 1 / inv_scale, and the
// histogram of |residual| * to_bin (the last bin: beyond the scale).
void Accumulate(const float* xs, const float* ys, const float* ds, int count, float pa, float pb,
                float pc, float inv_b, float inv_scale, float to_bin, double* sums,
                int* histogram) {
  const float last_bin = static_cast<float>(kMedianBins);
  for (int block = 0; block < count; block += kBlock) {
    const int n = std::min(kBlock, count - block);
    const float* const x = xs + block;
    const float* const y = ys + block;
    const float* const d = ds + block;
    float residual[kBlock];
    int bin[kBlock];
    for (int i = 0; i < n; ++i) {
      residual[i] = (d[i] - (pa * x[i] + pb * y[i] + pc)) * inv_b;
      bin[i] = static_cast<int>(std::min(std::abs(residual[i]) * to_bin, last_bin));
    }
    float acc[kSums][kLanes] = {};
    for (int i = 0; i < n; i += kLanes) {
      for (int l = 0; l < kLanes; ++l) {
        const float t = residual[i + l] * inv_scale;
        const float q = 1.0f - t * t;
        const float h = 0.5f * (q + std::abs(q));  // max(q, 0) without a branch
        const float w = h * h;
        const float wx = w * x[i + l], wy = w * y[i + l];
        acc[0][l] += wx * x[i + l];
        acc[1][l] += wx * y[i + l];
        acc[2][l] += wx;
        acc[3][l] += wy * y[i + l];
        acc[4][l] += wy;
        acc[5][l] += w;
        acc[6][l] += wx * d[i + l];
        acc[7][l] += wy * d[i + l];
        acc[8][l] += w * d[i + l];
      }
    }
    for (int i = 0; i < n; ++i) ++histogram[bin[i]];
    for (int k = 0; k < kSums; ++k) {
      for (int l = 0; l < kLanes; ++l) sums[k] += acc[k][l];
    }
  }
}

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
      xs_.push_back(static_cast<float>(x));
      ys_.push_back(static_cast<float>(y));
      ds_.push_back(static_cast<float>(d));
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
  for (std::vector<float>* a : {&xs_, &ys_, &ds_}) {
    a->reserve(grid + kLanes);
    a->clear();
  }
  if (disparity.type() == CV_32FC1) {
    Collect<float>(disparity, floor, rotation, first_row);
  } else if (disparity.type() == CV_8UC1) {
    Collect<std::uint8_t>(disparity, floor, rotation, first_row);
  } else {
    return e;
  }
  const int n = static_cast<int>(ds_.size());
  e.candidates = n;
  if (n < options_.min_inliers) return e;
  // Padding the fit ignores: far off every plane, weight 0, no bin.
  while (ds_.size() % kLanes != 0) {
    xs_.push_back(0.0f);
    ys_.push_back(0.0f);
    ds_.push_back(kFarPx);
  }

  // Seed: the band itself, d = ref + (v' - base) / increment.
  Plane p;
  p.b = 1.0 / floor.increment_rows_per_px;
  p.c = floor.reference_disparity_px + (rotation.cy_px - floor.base_row_px) * p.b;
  double scale = options_.window_rows;
  for (int it = 0; it < kIterations; ++it) {
    // One pass per iteration: each sample's row residual under the current
    // plane (how far it is above or below the plane's row for its
    // disparity) gives its Tukey weight at the current scale (zero outside
    // it) and goes into a histogram whose median is the next scale.
    const float inv_b = static_cast<float>(1.0 / p.b);
    const float pa = static_cast<float>(p.a), pb = static_cast<float>(p.b);
    const float pc = static_cast<float>(p.c);
    const float inv_scale = static_cast<float>(1.0 / scale);
    const float to_bin = static_cast<float>(kMedianBins / scale);
    std::array<int, kMedianBins + 1> histogram{};
    double sums[kSums] = {};
    Accumulate(xs_.data(), ys_.data(), ds_.data(), static_cast<int>(ds_.size()), pa, pb, pc, inv_b,
               inv_scale, to_bin, sums, histogram.data());
    const double sxx = sums[0], sxy = sums[1], sx = sums[2], syy = sums[3], sy = sums[4];
    const double sw = sums[5], sxd = sums[6], syd = sums[7], sd = sums[8];
    const double m[3][3] = {{sxx, sxy, sx}, {sxy, syy, sy}, {sx, sy, sw}};
    const double rhs[3] = {sxd, syd, sd};
    double solution[3];
    if (!Solve3(m, rhs, solution)) return e;
    p = Plane{solution[0], solution[1], solution[2]};
    if (!(p.b > 0.0)) return e;
    // The median |residual| of the samples inside the scale, read from the
    // histogram (a sort would cost most of the estimate).
    int inside = 0;
    for (int k = 0; k < kMedianBins; ++k) inside += histogram[k];
    if (inside < 3) return e;
    int below = 0, bin = 0;
    while (2 * (below + histogram[bin]) < inside) below += histogram[bin++];
    const double fraction = (0.5 * inside - below) / std::max(1, histogram[bin]);
    const double median = (bin + fraction) * scale / kMedianBins;
    scale = std::clamp(kTukey * kMadToSigma * median, kMinScaleRows, scale);
  }

  // The inliers of the final plane and their spread.
  double sum_r2 = 0.0, sum_x = 0.0, sum_x2 = 0.0;
  int inliers = 0;
  for (int i = 0; i < n; ++i) {
    const double r = (ds_[i] - (p.a * xs_[i] + p.b * ys_[i] + p.c)) / p.b;
    if (std::abs(r) >= scale) continue;
    ++inliers;
    sum_r2 += r * r;
    sum_x += xs_[i];
    sum_x2 += static_cast<double>(xs_[i]) * xs_[i];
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
