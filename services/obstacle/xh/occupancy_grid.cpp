#include "services/obstacle/xh/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace xhmap::xh {
namespace {

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

bool SameLayout(const XhMapLayout& a, const XhMapLayout& b) {
  return a.bands() == b.bands() && a.bins() == b.bins() && a.image_width() == b.image_width() &&
         a.min_disparity_px() == b.min_disparity_px() && a.bin_width_px() == b.bin_width_px();
}

}  // namespace

void ValidateGridOptions(const GridOptions& o) {
  Require(std::isfinite(o.resolution_m) && o.resolution_m > 0.0, "grid: resolution_m must be > 0");
  Require(o.width_cells >= 1 && o.height_cells >= 1, "grid: width and height must be >= 1 cell");
  Require(static_cast<long long>(o.width_cells) * o.height_cells <= 100000000LL,
          "grid: at most 1e8 cells");
  Require(std::isfinite(o.origin_x_m) && std::isfinite(o.origin_y_m),
          "grid: origin must be finite");
}

void XhCellValues(const XhMap& map, double baseline_m, const EvidenceOptions& evidence,
                  std::vector<std::int8_t>& out) {
  const XhMapLayout& l = map.layout;
  out.resize(static_cast<std::size_t>(l.cells()));
  const std::uint32_t free_floor = static_cast<std::uint32_t>(evidence.free_min_floor_pixels);
  for (int band = 0; band < l.bands(); ++band) {
    // Larger bins are nearer; the band's nearest obstacle limits free space.
    int nearest = -1;
    for (int bin = l.bins() - 1; bin >= 0; --bin) {
      const int i = l.Index(band, bin);
      out[i] = OccupancyFromEvidence(map.counts[i], CellDisparity(map, i), baseline_m, evidence);
      if (nearest < 0 && out[i] != grid::kOccupancyFree) nearest = bin;
    }
    for (int bin = 0; bin < l.bins(); ++bin) {
      const int i = l.Index(band, bin);
      if (out[i] != grid::kOccupancyFree) continue;
      out[i] = (bin > nearest && map.floor_counts[i] >= free_floor) ? grid::kOccupancyFree
                                                                    : grid::kOccupancyUnknown;
    }
  }
}

GridRasterizer::GridRasterizer(const GridOptions& grid, const EvidenceOptions& evidence)
    : grid_(grid), evidence_(evidence) {
  ValidateGridOptions(grid_);
  ValidateEvidenceOptions(evidence_);
}

bool GridRasterizer::LookupIsCurrent(const XhMapLayout& layout, const GroundProjection& p) const {
  const GroundProjection& q = lookup_projection_;
  return have_lookup_ && SameLayout(layout, lookup_layout_) &&
         p.geometry.focal_px == q.geometry.focal_px &&
         p.geometry.baseline_m == q.geometry.baseline_m && p.geometry.cx_px == q.geometry.cx_px &&
         p.camera_height_m == q.camera_height_m &&
         std::abs(p.pitch_rad - q.pitch_rad) <= kPitchTolerance;
}

void GridRasterizer::BuildLookup(const XhMapLayout& l, const GroundProjection& p) {
  const std::size_t n = static_cast<std::size_t>(grid_.width_cells) * grid_.height_cells;
  xh_cell_of_grid_cell_.resize(n);
  depth_of_grid_cell_.resize(n);
  const double fb = p.geometry.focal_px * p.geometry.baseline_m;
  for (int row = 0; row < grid_.height_cells; ++row) {
    const double y = grid_.origin_y_m + (row + 0.5) * grid_.resolution_m;
    for (int col = 0; col < grid_.width_cells; ++col) {
      const double x = grid_.origin_x_m + (col + 0.5) * grid_.resolution_m;
      int cell = -1;
      double u = 0.0;
      double depth = 0.0;
      if (p.FromBase(x, y, u, depth)) {
        const int bin = l.BinOf(static_cast<float>(fb / depth));
        const double column = std::floor(u + 0.5);
        if (bin >= 0 && column >= 0.0 && column < l.image_width()) {
          cell = l.Index(l.BandOf(static_cast<int>(column)), bin);
        }
      }
      xh_cell_of_grid_cell_[static_cast<std::size_t>(row) * grid_.width_cells + col] = cell;
      depth_of_grid_cell_[static_cast<std::size_t>(row) * grid_.width_cells + col] =
          cell < 0 ? std::numeric_limits<float>::infinity() : static_cast<float>(depth);
    }
  }
  lookup_layout_ = l;
  lookup_projection_ = p;
  have_lookup_ = true;
}

void GridRasterizer::Rasterize(const XhMap& map, const GroundProjection& projection,
                               OccupancyGrid& grid, double free_to_depth_m) {
  const XhMapLayout& l = map.layout;
  if (!LookupIsCurrent(l, projection)) BuildLookup(l, projection);
  XhCellValues(map, projection.geometry.baseline_m, evidence_, cell_values_);

  grid.resolution_m = grid_.resolution_m;
  grid.width = grid_.width_cells;
  grid.height = grid_.height_cells;
  grid.origin_x_m = grid_.origin_x_m;
  grid.origin_y_m = grid_.origin_y_m;
  grid.data.resize(xh_cell_of_grid_cell_.size());
  for (std::size_t i = 0; i < grid.data.size(); ++i) {
    const int cell = xh_cell_of_grid_cell_[i];
    grid.data[i] =
        cell < 0 ? grid::kOccupancyUnknown : cell_values_[static_cast<std::size_t>(cell)];
    if (grid.data[i] == grid::kOccupancyFree && depth_of_grid_cell_[i] > free_to_depth_m) {
      grid.data[i] = grid::kOccupancyUnknown;
    }
  }

  // Near bins are shallower than a grid cell, so cell centres may miss
  // them: every obstacle cell also marks the grid cells along its band's
  // columns at its pixels' centroid depth.
  const double fb = projection.geometry.focal_px * projection.geometry.baseline_m;
  const bool pool = evidence_.pool_in_grid_cells;
  if (pool) {
    pooled_count_.assign(grid.data.size(), 0.0);
    pooled_area_.assign(grid.data.size(), 0.0);
  }
  for (int i = 0; i < l.cells(); ++i) {
    const std::uint32_t count = map.counts[static_cast<std::size_t>(i)];
    if (count == 0) continue;
    const std::int8_t cell_value = cell_values_[static_cast<std::size_t>(i)];
    const bool obstacle = cell_value >= grid::kOccupancyObstacleMin;
    if (!obstacle && !pool) continue;
    const double disparity = map.disparity_sum[static_cast<std::size_t>(i)] / count;
    if (!(disparity > 0.0)) continue;
    const double depth = fb / disparity;
    if (obstacle) {
      AlongBand(l, projection, grid, i, depth,
                [&](std::size_t g, double) { grid.data[g] = std::max(grid.data[g], cell_value); });
    } else {
      const double area = VisibleAreaM2(count, disparity, projection.geometry.baseline_m);
      AlongBand(l, projection, grid, i, depth, [&](std::size_t g, double share) {
        pooled_count_[g] += share * count;
        pooled_area_[g] += share * area;
      });
    }
  }
  if (!pool) return;
  // Shares are fractions of whole pixels: a pooled count of 24.9999999
  // is 25.
  constexpr double kShareRounding = 1e-9;
  for (std::size_t g = 0; g < grid.data.size(); ++g) {
    const std::int8_t pooled =
        OccupancyFromArea(pooled_count_[g] + kShareRounding, pooled_area_[g], evidence_);
    if (pooled >= grid::kOccupancyObstacleMin) grid.data[g] = std::max(grid.data[g], pooled);
  }
}

template <typename Mark>
void GridRasterizer::AlongBand(const XhMapLayout& l, const GroundProjection& projection,
                               const OccupancyGrid& grid, int cell, double depth, Mark mark) const {
  const int band = cell / l.bins();
  const double u0 = l.BandBegin(band);
  const double u1 = l.BandEnd(band) - 1;
  const double step_px = std::max(0.5 * grid.resolution_m * projection.geometry.focal_px / depth,
                                  1e-3 * (u1 - u0 + 1.0));
  const int steps = static_cast<int>(std::ceil((u1 - u0) / step_px));
  const double share = 1.0 / (steps + 1);
  // At one depth x is fixed and y linear in the column.
  double x = 0.0, y0 = 0.0, y1 = 0.0;
  projection.ToBase(u0, depth, x, y0);
  projection.ToBase(u1, depth, x, y1);
  for (int k = 0; k <= steps; ++k) {
    const double y = steps > 0 ? y0 + (y1 - y0) * k / steps : y0;
    int col = 0;
    int row = 0;
    if (!grid.CellOf(x, y, col, row)) continue;
    mark(static_cast<std::size_t>(row) * grid.width + col, share);
  }
}

}  // namespace xhmap::xh
