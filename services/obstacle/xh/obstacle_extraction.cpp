#include "services/obstacle/xh/obstacle_extraction.h"

#include "services/obstacle/xh/occupancy_grid.h"

#include <algorithm>
#include <stdexcept>

namespace xhmap::xh {

void ValidateExtractionOptions(const ExtractionOptions& o) {
  if (o.min_detection_pixels < 1) {
    throw std::invalid_argument("extraction: min_detection_pixels must be at least 1");
  }
}

ObstacleExtractor::ObstacleExtractor(const ExtractionOptions& options,
                                     const EvidenceOptions& evidence)
    : options_(options), evidence_(evidence) {
  ValidateExtractionOptions(options_);
  ValidateEvidenceOptions(evidence_);
}

void ObstacleExtractor::Extract(const XhMap& map, const GroundProjection& projection,
                                std::vector<Detection>& out) {
  const XhMapLayout& l = map.layout;
  const std::size_t cells = static_cast<std::size_t>(l.cells());
  label_.assign(cells, -1);
  stack_.resize(cells);
  obstacle_.resize(cells);
  for (int i = 0; i < l.cells(); ++i) {
    obstacle_[i] = IsObstacleCell(map.counts[i], CellDisparity(map, i),
                                  projection.geometry.baseline_m, evidence_);
  }
  // Groups are disjoint and each has a cell, so there are at most 'cells'.
  if (out.capacity() < cells) out.reserve(cells);
  out.clear();

  const double fb = projection.geometry.focal_px * projection.geometry.baseline_m;
  const int reach = options_.eight_connected ? 1 : 0;

  for (int start = 0; start < l.cells(); ++start) {
    if (label_[start] >= 0 || !obstacle_[start]) continue;
    Detection det;
    det.first_band = det.first_bin = 1 << 30;
    det.last_band = det.last_bin = -1;
    double column_sum = 0.0;
    double disparity_sum = 0.0;
    const int id = static_cast<int>(out.size());
    int top = 0;
    stack_[top++] = start;
    label_[start] = id;
    while (top > 0) {
      const int cell = stack_[--top];
      const int band = cell / l.bins();
      const int bin = cell % l.bins();
      det.pixel_count += map.counts[cell];
      ++det.cell_count;
      column_sum += map.column_sum[cell];
      disparity_sum += map.disparity_sum[cell];
      det.first_band = std::min(det.first_band, band);
      det.last_band = std::max(det.last_band, band);
      det.first_bin = std::min(det.first_bin, bin);
      det.last_bin = std::max(det.last_bin, bin);
      for (int db = -1; db <= 1; ++db) {
        for (int dk = -1; dk <= 1; ++dk) {
          if ((db == 0 && dk == 0) || (reach == 0 && db != 0 && dk != 0)) continue;
          const int nb = band + db;
          const int nk = bin + dk;
          if (nb < 0 || nb >= l.bands() || nk < 0 || nk >= l.bins()) continue;
          const int n = l.Index(nb, nk);
          if (label_[n] >= 0 || !obstacle_[n]) continue;
          label_[n] = id;
          stack_[top++] = n;
        }
      }
    }
    if (det.pixel_count < static_cast<std::uint32_t>(options_.min_detection_pixels)) {
      // Still labelled, so its cells are not visited again.
      continue;
    }
    det.u_px = column_sum / det.pixel_count;
    det.disparity_px = disparity_sum / det.pixel_count;
    det.depth_m = fb / det.disparity_px;
    det.lateral_m = LateralFromColumn(projection.geometry, det.u_px, det.depth_m);
    projection.ToBase(det.u_px, det.depth_m, det.x_m, det.y_m);
    det.width_m = (l.BandEnd(det.last_band) - l.BandBegin(det.first_band)) * det.depth_m /
                  projection.geometry.focal_px;
    det.depth_extent_m = fb / l.BinLowEdge(det.first_bin) - fb / l.BinHighEdge(det.last_bin);
    out.push_back(det);
  }
  std::sort(out.begin(), out.end(),
            [](const Detection& a, const Detection& b) { return a.depth_m < b.depth_m; });
}

}  // namespace xhmap::xh
