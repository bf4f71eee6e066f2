#ifndef XHMAP_XH_OCCUPANCY_GRID_H_
#define XHMAP_XH_OCCUPANCY_GRID_H_

#include <cstdint>
#include <limits>
#include <vector>

#include "services/common/grid/occupancy_grid.h"
#include "services/obstacle/xh/evidence.h"
#include "services/obstacle/xh/ground_projection.h"
#include "services/obstacle/xh/xh_map.h"

namespace xhmap::xh {

// Metric grid in base_link: cell (col, row) covers
// [origin_x + col res, origin_x + (col + 1) res) x [origin_y + row res, ...).
struct GridOptions {
  double resolution_m = 0.1;  // [m]
  int width_cells = 80;       // along x
  int height_cells = 80;      // along y
  double origin_x_m = 0.0;    // [m] corner of cell (0, 0)
  double origin_y_m = -4.0;   // [m]
};

void ValidateGridOptions(const GridOptions& options);

// The grid data type is shared with clients.
using grid::OccupancyGrid;

// Per XH-map cell grid value: OccupancyFromEvidence for obstacle cells
// (judged at the cell's mean disparity); free in front of (at larger
// disparity than) the band's nearest obstacle where enough floor was seen;
// unknown elsewhere.
void XhCellValues(const XhMap& map, double baseline_m, const EvidenceOptions& evidence,
                  std::vector<std::int8_t>& out);

// Mean disparity of a cell's pixels [px] (0 for an empty cell).
inline double CellDisparity(const XhMap& map, int cell) {
  const std::uint32_t n = map.counts[static_cast<std::size_t>(cell)];
  return n == 0 ? 0.0 : map.disparity_sum[static_cast<std::size_t>(cell)] / n;
}

// Rasterises XH-map cells into the metric grid. Each grid cell takes the
// value of the XH-map cell its centre falls in (band by column, bin by
// disparity through Thales); cells outside the field of view or the
// disparity range are unknown. Each obstacle cell also marks the grid cells
// along its band's columns at its pixels' centroid depth, so near cells,
// shallower than a grid cell, are neither lost nor shrunk to one cell. With
// EvidenceOptions::pool_in_grid_cells the other cells' pixels are shared out
// the same way and summed per grid cell.
class GridRasterizer {
 public:
  GridRasterizer(const GridOptions& grid, const EvidenceOptions& evidence);

  // After the first call, does not allocate. The grid cell -> XH cell table
  // is rebuilt when the camera, layout or camera height change, or the
  // pitch moves by more than kPitchTolerance.
  // A free XH cell spans its whole disparity bin (0.6 m deep at 6 m for
  // the demo camera); grid cells deeper than 'free_to_depth_m' (along the
  // optical axis, where the floor was last seen) stay unknown instead.
  void Rasterize(const XhMap& map, const GroundProjection& projection, OccupancyGrid& grid,
                 double free_to_depth_m = std::numeric_limits<double>::infinity());

  static constexpr double kPitchTolerance = 0.01;  // [rad]

 private:
  bool LookupIsCurrent(const XhMapLayout& layout, const GroundProjection& projection) const;
  void BuildLookup(const XhMapLayout& layout, const GroundProjection& projection);
  // Calls mark(grid index, share) for the grid cells along XH cell 'cell''s
  // band columns at 'depth' [m], in steps of half a grid cell; the shares
  // of the steps that fall inside the grid sum to at most 1.
  template <typename Mark>
  void AlongBand(const XhMapLayout& layout, const GroundProjection& projection,
                 const OccupancyGrid& grid, int cell, double depth, Mark mark) const;

  GridOptions grid_;
  EvidenceOptions evidence_;
  std::vector<int> xh_cell_of_grid_cell_;
  std::vector<float> depth_of_grid_cell_;  // [m] of its centre, +inf outside the view
  std::vector<std::int8_t> cell_values_;
  std::vector<double> pooled_count_;  // per grid cell (pool_in_grid_cells)
  std::vector<double> pooled_area_;   // [m^2]
  bool have_lookup_ = false;
  XhMapLayout lookup_layout_;
  GroundProjection lookup_projection_;
};

}  // namespace xhmap::xh

#endif  // XHMAP_XH_OCCUPANCY_GRID_H_
