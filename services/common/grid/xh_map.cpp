#include "services/common/grid/xh_map.h"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace xhmap::grid {
namespace {

constexpr int kMaxBins = 254;  // bins and a reject slot fit in a byte

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("XH-map options: ") + what);
}

}  // namespace

void ValidateXhMapOptions(const XhMapOptions& o) {
  Require(o.band_count >= 1, "band_count must be at least 1");
  Require(std::isfinite(o.bin_width_px) && o.bin_width_px > 0.0, "bin_width_px must be > 0");
  Require(std::isfinite(o.min_disparity_px) && std::isfinite(o.max_disparity_px),
          "disparities must be finite");
  Require(o.min_disparity_px - 0.5 * o.bin_width_px > 0.0,
          "the first bin must lie above 0 px (min_disparity_px > bin_width_px / 2)");
  Require(o.max_disparity_px >= o.min_disparity_px,
          "max_disparity_px must not be below min_disparity_px");
  const double steps = (o.max_disparity_px - o.min_disparity_px) / o.bin_width_px;
  Require(std::abs(steps - std::round(steps)) < 1e-6,
          "max_disparity_px - min_disparity_px must be a whole number of bins");
  Require(std::round(steps) + 1 <= kMaxBins, "at most 254 bins");
}

XhMapLayout::XhMapLayout(const XhMapOptions& o, int image_width) {
  ValidateXhMapOptions(o);
  if (image_width < o.band_count) {
    throw std::invalid_argument("XH-map: image width " + std::to_string(image_width) +
                                " is below the band count " + std::to_string(o.band_count));
  }
  bands_ = o.band_count;
  width_ = image_width;
  bin_width_ = o.bin_width_px;
  min_disparity_ = o.min_disparity_px;
  bins_ = static_cast<int>(std::lround((o.max_disparity_px - o.min_disparity_px) / bin_width_)) + 1;
  range_lo_ = static_cast<float>(min_disparity_ - 0.5 * bin_width_);
  range_hi_ = static_cast<float>(min_disparity_ + (bins_ - 0.5) * bin_width_);
  inv_bin_width_ = static_cast<float>(1.0 / bin_width_);
}

void XhMap::Reset(const XhMapLayout& new_layout) {
  layout = new_layout;
  const std::size_t n = static_cast<std::size_t>(layout.cells());
  counts.assign(n, 0);
  floor_counts.assign(n, 0);
  column_sum.assign(n, 0.0);
  disparity_sum.assign(n, 0.0);
}

std::uint64_t XhMap::TotalCount() const {
  return std::accumulate(counts.begin(), counts.end(), std::uint64_t{0});
}

}  // namespace xhmap::grid
