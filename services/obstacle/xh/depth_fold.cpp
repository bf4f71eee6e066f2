#include "services/obstacle/xh/depth_fold.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace xhmap::xh {
namespace {

constexpr int kMaxWindowBins = 64;

DepthFoldOptions Validated(const DepthFoldOptions& o) {
  ValidateDepthFoldOptions(o);
  return o;
}

}  // namespace

void ValidateDepthFoldOptions(const DepthFoldOptions& o) {
  if (!(std::isfinite(o.window_sigmas) && o.window_sigmas >= 0.0 && o.window_sigmas <= 10.0)) {
    throw std::invalid_argument("depth fold: window_sigmas must be in [0, 10]");
  }
  if (!(std::isfinite(o.ratio) && o.ratio > 0.0 && o.ratio <= 1.0)) {
    throw std::invalid_argument("depth fold: ratio must be in (0, 1]");
  }
}

DepthFolder::DepthFolder(const DepthFoldOptions& options) : options_(Validated(options)) {}

std::uint64_t DepthFolder::Fold(double noise_px, XhMap& map) {
  const XhMapLayout& l = map.layout;
  if (!(noise_px > 0.0) || options_.window_sigmas <= 0.0 || l.bins() < 2) return 0;
  // Every bin a cell's pixels reach within the window, partly or whole.
  const double reach_bins = options_.window_sigmas * noise_px / (l.BinCentre(1) - l.BinCentre(0));
  const int window = std::min(kMaxWindowBins, static_cast<int>(std::ceil(reach_bins)));
  if (window < 1) return 0;
  const int bins = l.bins();
  if (static_cast<int>(band_counts_.size()) < bins) band_counts_.resize(bins);
  std::uint64_t moved = 0;
  for (int band = 0; band < l.bands(); ++band) {
    const int base = l.Index(band, 0);
    std::copy_n(map.counts.begin() + base, bins, band_counts_.begin());
    for (int k = 0; k < bins; ++k) {
      const std::uint32_t c = band_counts_[k];
      if (c == 0) continue;
      int peak = k;
      for (int j = std::max(0, k - window); j <= std::min(bins - 1, k + window); ++j) {
        if (band_counts_[j] > band_counts_[peak]) peak = j;
      }
      if (peak == k || c >= options_.ratio * band_counts_[peak]) continue;
      const int from = base + k, to = base + peak;
      map.counts[to] += map.counts[from];
      map.column_sum[to] += map.column_sum[from];
      map.disparity_sum[to] += map.disparity_sum[from];
      moved += map.counts[from];
      map.counts[from] = 0;
      map.column_sum[from] = 0.0;
      map.disparity_sum[from] = 0.0;
    }
  }
  return moved;
}

}  // namespace xhmap::xh
