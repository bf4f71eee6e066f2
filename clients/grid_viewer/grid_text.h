#ifndef XHMAP_CLIENTS_GRID_TEXT_H_
#define XHMAP_CLIENTS_GRID_TEXT_H_

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "services/common/grid/occupancy_grid.h"

namespace xhmap::clients {

// A nav_msgs/OccupancyGrid reduced to what drawing needs: its layout and its
// cells, borrowed from the message. Cells are row-major from the origin
// cell: column index along base_link x (forward), row index along y (left).
// Values: -1 unknown, 0 free, 1..100 occupied probability.
struct GridView : grid::GridLayout {
  const std::int8_t* cells = nullptr;
};

// The view of a received nav_msgs/OccupancyGrid (the generated type, or
// anything with its accessors), which must outlive it; false when its
// data does not hold width x height cells.
template <typename GridMessage>
bool ViewOfMessage(const GridMessage& g, GridView* view) {
  constexpr std::uint32_t kMaxSide = std::numeric_limits<int>::max();
  const std::uint32_t width = g.info().width(), height = g.info().height();
  if (width > kMaxSide || height > kMaxSide ||
      g.data().size() != static_cast<std::uint64_t>(width) * height) {
    return false;
  }
  view->width = static_cast<int>(width);
  view->height = static_cast<int>(height);
  view->resolution_m = g.info().resolution();
  view->origin_x_m = g.info().origin().position().x();
  view->origin_y_m = g.info().origin().position().y();
  view->cells = reinterpret_cast<const std::int8_t*>(g.data().data());
  return true;
}

// Draws the grid as text, forward up and left to the left, at most
// 'max_columns' x 'max_rows' characters (cells are pooled, the most occupied
// wins): '#' shown occupied (grid::IsShownOccupied, >= 50), '+' 1..49, '.' free, ' ' unknown, '^'
// the robot (base_link origin) when it lies inside the grid.
std::vector<std::string> DrawGrid(const GridView& grid, int max_columns, int max_rows);

// A track as the terminal lists it (base_link, metres and seconds).
struct TrackLine {
  std::uint32_t id = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  std::uint32_t detections = 0;
  double age_s = 0.0;
};

// "#3  at x 2.05 y +0.48 m  moving 0.10 m/s (vx +0.00 vy +0.10)  45 hits in 3.0 s"
std::string FormatTrack(const TrackLine& track);

}  // namespace xhmap::clients

#endif  // XHMAP_CLIENTS_GRID_TEXT_H_
