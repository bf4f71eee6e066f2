#ifndef XHMAP_GRID_OCCUPANCY_GRID_H_
#define XHMAP_GRID_OCCUPANCY_GRID_H_

#include <cstddef>
#include <cstdint>
#include <vector>

namespace xhmap::grid {

// Size, resolution and origin of a metric grid, laid out as
// nav_msgs/OccupancyGrid: cell (col, row) covers [origin_x + col res,
// origin_x + (col + 1) res) x [origin_y + row res, ...), columns along x,
// unit orientation.
struct GridLayout {
  double resolution_m = 0.1;  // [m]
  int width = 0;              // [cells] along x
  int height = 0;             // [cells] along y
  double origin_x_m = 0.0;    // [m] corner of cell (0, 0)
  double origin_y_m = 0.0;    // [m]

  // Cell containing point (x, y) [m]; false outside the grid.
  bool CellOf(double x_m, double y_m, int& col, int& row) const;
  void CellCentre(int col, int row, double& x_m, double& y_m) const;
  std::size_t Index(int col, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(col);
  }
};

// An occupancy grid: cell values (cell_values.h) row-major from the origin
// cell, data.size() == width * height.
struct OccupancyGrid : GridLayout {
  std::vector<std::int8_t> data;  // [row * width + col]

  std::int8_t At(int col, int row) const { return data[Index(col, row)]; }
};

}  // namespace xhmap::grid

#endif  // XHMAP_GRID_OCCUPANCY_GRID_H_
