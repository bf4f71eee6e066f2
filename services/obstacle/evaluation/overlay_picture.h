#ifndef XHMAP_EVALUATION_OVERLAY_PICTURE_H_
#define XHMAP_EVALUATION_OVERLAY_PICTURE_H_

#include <vector>

#include <opencv2/core.hpp>

#include "services/common/grid/occupancy_grid.h"
#include "services/obstacle/evaluation/grid_score.h"

namespace xhmap::evaluation {

// BGR colours of the overlay.
inline const cv::Vec3b kReferenceOnlyColour(0, 0, 255);  // red: reference cell, grid not occupied
inline const cv::Vec3b kGridOnlyColour(0, 200, 0);       // green: occupied, no reference cell
inline const cv::Vec3b kBothColour(0, 230, 255);         // yellow: both
inline const cv::Vec3b kFreeColour(255, 255, 255);       // white: grid free
inline const cv::Vec3b kUnknownColour(190, 190, 190);    // grey: grid unknown

// The grid seen from above as pictures::RenderOccupancyGrid shows it (x
// forward up the picture, y left to the left), 'cell_px' pixels a cell,
// with the reference cells over it and a blue line at each range edge.
cv::Mat RenderOverlay(const grid::OccupancyGrid& grid, const ReferenceCells& reference,
                      const std::vector<double>& edges_m, int cell_px = 4);

}  // namespace xhmap::evaluation

#endif  // XHMAP_EVALUATION_OVERLAY_PICTURE_H_
