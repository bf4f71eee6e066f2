#include "clients/grid_viewer/grid_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "services/common/grid/cell_values.h"

namespace xhmap::clients {

std::vector<std::string> DrawGrid(const GridView& grid, int max_columns, int max_rows) {
  if (grid.width <= 0 || grid.height <= 0 || grid.cells == nullptr) return {};
  // Screen rows run along x (forward = up), screen columns along y (left = left).
  const int pool = std::max(
      {1, (grid.width + max_rows - 1) / max_rows, (grid.height + max_columns - 1) / max_columns});
  const int rows = (grid.width + pool - 1) / pool;
  const int cols = (grid.height + pool - 1) / pool;
  std::vector<std::string> lines(rows, std::string(cols, ' '));
  for (int s = 0; s < rows; ++s) {
    for (int k = 0; k < cols; ++k) {
      int best = -1;
      for (int dx = 0; dx < pool; ++dx) {
        const int cx = grid.width - 1 - (s * pool + dx);
        if (cx < 0) continue;
        for (int dy = 0; dy < pool; ++dy) {
          const int cy = grid.height - 1 - (k * pool + dy);
          if (cy < 0) continue;
          best = std::max<int>(best, grid.cells[grid.Index(cx, cy)]);
        }
      }
      lines[s][k] = best < grid::kOccupancyFree    ? ' '
                    : best == grid::kOccupancyFree ? '.'
                    : grid::IsShownOccupied(best)  ? '#'
                                                   : '+';
    }
  }
  // The cell of base_link's origin, if it is in the grid (tested as
  // doubles: a received origin can be anything, and no int holds most).
  const double robot_xf = std::floor(-grid.origin_x_m / grid.resolution_m);
  const double robot_yf = std::floor(-grid.origin_y_m / grid.resolution_m);
  if (robot_xf >= 0.0 && robot_xf < grid.width && robot_yf >= 0.0 && robot_yf < grid.height) {
    const int robot_x = static_cast<int>(robot_xf), robot_y = static_cast<int>(robot_yf);
    lines[(grid.width - 1 - robot_x) / pool][(grid.height - 1 - robot_y) / pool] = '^';
  }
  return lines;
}

std::string FormatTrack(const TrackLine& t) {
  char line[160];
  std::snprintf(line, sizeof line,
                "#%-3u at x %5.2f y %+5.2f m  moving %4.2f m/s (vx %+5.2f vy %+5.2f)  %u hits in "
                "%.1f s",
                static_cast<unsigned>(t.id), t.x_m, t.y_m, std::hypot(t.vx_mps, t.vy_mps), t.vx_mps,
                t.vy_mps, static_cast<unsigned>(t.detections), t.age_s);
  return line;
}

}  // namespace xhmap::clients
