#include "services/obstacle/xh/v_disparity.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace xhmap::xh {
namespace {

constexpr int kMaxPeakHalfWidth = 40;   // [rows]
constexpr double kPeakFraction = 0.25;  // of the peak's smoothed count

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

int VDisparity::LevelCount(double min, double max, double width) {
  return static_cast<int>(std::lround((max - min) / width)) + 1;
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
  // One spare fine bin past the last, for the pixels outside the bins.
  fine_.assign((static_cast<std::size_t>(levels_) * sub_ + 1) * rows_, 0);
  level_.assign(static_cast<std::size_t>(rows_), 0);
  smooth_.assign(static_cast<std::size_t>(rows_), 0.0);
}

void VDisparity::Clear() { std::fill(fine_.begin(), fine_.end(), 0u); }

template <typename T>
void VDisparity::AddRows(const cv::Mat& disparity, int step) {
  const int fine_bins = levels_ * sub_;
  const float top = static_cast<float>(fine_bins);
  const std::size_t rows = static_cast<std::size_t>(rows_);
  const float lo = lo_f_, inv_width = inv_fine_width_f_;
  std::uint32_t* const fine = fine_.data();
  // A pixel outside the bins (no match, NaN, out of range) goes to the
  // spare bin past the last: no branch on the pixel (real frames mix them
  // at random, which no branch predictor learns).
  auto bin = [&](T raw) {
    const float d = static_cast<float>(raw);
    const float t = (d - lo) * inv_width;
    const bool in = d > 0.0f && t >= 0.0f && t < top;
    return in ? std::min(fine_bins - 1, static_cast<int>(t)) : fine_bins;
  };
  // kRowsAtOnce rows side by side: neighbouring pixels of a row mostly share
  // a bin, and one counter incremented again and again waits for its last
  // increment each time; counters of different rows do not.
  constexpr int kRowsAtOnce = 4;
  int v = 0;
  for (; v + kRowsAtOnce <= disparity.rows; v += kRowsAtOnce) {
    const T* row[kRowsAtOnce];
    for (int k = 0; k < kRowsAtOnce; ++k) row[k] = disparity.ptr<T>(v + k);
    std::uint32_t* const column = fine + v;  // bin f of row v + k at column[f * rows + k]
    for (int u = 0; u < disparity.cols; u += step) {
      for (int k = 0; k < kRowsAtOnce; ++k) {
        ++column[static_cast<std::size_t>(bin(row[k][u])) * rows + k];
      }
    }
  }
  for (; v < disparity.rows; ++v) {
    const T* row = disparity.ptr<T>(v);
    for (int u = 0; u < disparity.cols; u += step) {
      ++fine[static_cast<std::size_t>(bin(row[u])) * rows + v];
    }
  }
}

void VDisparity::Add(const cv::Mat& disparity, int column_step) {
  Require(disparity.type() == CV_32FC1 || disparity.type() == CV_8UC1,
          "VDisparity: disparity must be CV_32FC1 or CV_8UC1");
  Require(disparity.rows == rows_, "VDisparity: frame has the wrong number of rows");
  const int step = std::max(1, column_step);
  if (disparity.type() == CV_32FC1) {
    AddRows<float>(disparity, step);
  } else {
    AddRows<std::uint8_t>(disparity, step);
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

}  // namespace xhmap::xh
