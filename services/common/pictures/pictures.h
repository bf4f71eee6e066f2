#ifndef XHMAP_PICTURES_PICTURES_H_
#define XHMAP_PICTURES_PICTURES_H_

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "services/common/grid/occupancy_grid.h"
#include "services/common/grid/xh_map.h"
#include "services/common/pictures/drawing.h"

namespace xhmap::pictures {

// Pictures for people: BGR images with borders, axes and legends.

// A detected obstacle as the grid picture draws it.
struct DetectionMark {
  double x_m = 0.0;  // base_link position [m]
  double y_m = 0.0;
  double width_m = 0.0;  // [m]
};

// A tracked obstacle as the grid picture draws it.
struct TrackMark {
  std::uint32_t id = 0;
  double x_m = 0.0;  // base_link position [m]
  double y_m = 0.0;
  double vx_mps = 0.0;  // base_link velocity [m/s]
  double vy_mps = 0.0;
  double width_m = 0.0;  // [m]
};

// The grid seen from above, x forward pointing up the picture and y left
// pointing left; the robot (base_link origin) is a red triangle. Free is
// white, unknown grey, occupied from orange (kOccupancyObstacleMin) to black
// (kOccupancyMax); metre
// lines are drawn. Detections are blue circles of their width with their
// distance; tracks green circles with their id and an arrow to where they
// will be in one second. 'cell_px' is the size of one cell on screen.
cv::Mat RenderOccupancyGrid(const grid::OccupancyGrid& grid,
                            const std::vector<DetectionMark>& detections, int cell_px = 6,
                            const std::vector<TrackMark>& tracks = {});

// The XH-map as a heat map: bands left to right, bins with the nearest at
// the bottom; colour is log(1 + count); floor-only cells are outlined.
cv::Mat RenderXhMap(const grid::XhMap& map, int cell_px = 18);

}  // namespace xhmap::pictures

#endif  // XHMAP_PICTURES_PICTURES_H_
