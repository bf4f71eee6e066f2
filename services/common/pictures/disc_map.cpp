#include "services/common/pictures/disc_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace xhmap::pictures {
namespace {

// Largest picture side [px]: the map is for people, not for planning.
constexpr double kMaxSidePx = 4096.0;

void Require(bool ok, const char* option, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("disc map option ") + option + ": " + rule);
}

void FillDisc(cv::Mat& image, cv::Point2d centre, double diameter_px) {
  const double r = 0.5 * diameter_px;
  const int row_begin = std::max(0, static_cast<int>(std::floor(centre.y - r)));
  const int row_end = std::min(image.rows, static_cast<int>(std::ceil(centre.y + r)) + 1);
  const int col_begin = std::max(0, static_cast<int>(std::floor(centre.x - r)));
  const int col_end = std::min(image.cols, static_cast<int>(std::ceil(centre.x + r)) + 1);
  for (int row = row_begin; row < row_end; ++row) {
    const double dy = row + 0.5 - centre.y;
    unsigned char* line = image.ptr<unsigned char>(row);
    for (int col = col_begin; col < col_end; ++col) {
      const double dx = col + 0.5 - centre.x;
      if (dx * dx + dy * dy <= r * r) line[col] = kDiscMapDisc;
    }
  }
}

}  // namespace

void ValidateDiscMapOptions(const DiscMapOptions& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  Require(positive(o.scale_px_per_count), "scale_px_per_count", "must be > 0");
  Require(positive(o.max_diameter_px), "max_diameter_px", "must be > 0");
  Require(positive(o.resolution_m), "resolution_m", "must be > 0");
  Require(positive(o.width_m) && o.width_m / o.resolution_m <= kMaxSidePx + 1e-6, "width_m",
          "must be > 0 and at most 4096 pixels of resolution_m");
  Require(positive(o.depth_m) && o.depth_m / o.resolution_m <= kMaxSidePx + 1e-6, "depth_m",
          "must be > 0 and at most 4096 pixels of resolution_m");
}

cv::Size DiscMapSize(const DiscMapOptions& o) {
  return {std::max(1, static_cast<int>(std::lround(o.width_m / o.resolution_m))),
          std::max(1, static_cast<int>(std::lround(o.depth_m / o.resolution_m)))};
}

cv::Point2d DiscMapPoint(const DiscMapOptions& o, double x_m, double z_m) {
  const cv::Size size = DiscMapSize(o);
  return {0.5 * size.width + x_m / o.resolution_m, size.height - z_m / o.resolution_m};
}

void RenderDiscMap(const grid::XhMap& map, const DiscCamera& camera, const DiscMapOptions& o,
                   cv::Mat& out) {
  out.create(DiscMapSize(o), CV_8UC1);
  // Row by row: cv::Mat::setTo allocates.
  for (int row = 0; row < out.rows; ++row) {
    unsigned char* line = out.ptr<unsigned char>(row);
    std::fill(line, line + out.cols, kDiscMapEmpty);
  }
  const grid::XhMapLayout& layout = map.layout;
  if (map.counts.size() != static_cast<std::size_t>(layout.cells())) return;
  const double fb = camera.focal_px * camera.baseline_m;
  for (int band = 0; band < layout.bands(); ++band) {
    for (int bin = 0; bin < layout.bins(); ++bin) {
      const std::uint32_t q = map.Count(band, bin);
      if (q == 0) continue;
      const double z = fb / layout.BinCentre(bin);
      const double x = (layout.BandCentre(band) - camera.cx_px) * z / camera.focal_px;
      const double diameter = std::min(q * o.scale_px_per_count, o.max_diameter_px);
      FillDisc(out, DiscMapPoint(o, x, z), diameter);
    }
  }
}

}  // namespace xhmap::pictures
