#include "services/common/grid/occupancy_grid.h"

#include <cmath>

namespace xhmap::grid {

bool GridLayout::CellOf(double x_m, double y_m, int& col, int& row) const {
  const double fx = std::floor((x_m - origin_x_m) / resolution_m);
  const double fy = std::floor((y_m - origin_y_m) / resolution_m);
  if (!(fx >= 0.0 && fx < width && fy >= 0.0 && fy < height)) return false;
  col = static_cast<int>(fx);
  row = static_cast<int>(fy);
  return true;
}

void GridLayout::CellCentre(int col, int row, double& x_m, double& y_m) const {
  x_m = origin_x_m + (col + 0.5) * resolution_m;
  y_m = origin_y_m + (row + 0.5) * resolution_m;
}

}  // namespace xhmap::grid
