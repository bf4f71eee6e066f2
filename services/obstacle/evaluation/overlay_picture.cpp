#include "services/obstacle/evaluation/overlay_picture.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "services/common/grid/cell_values.h"

namespace xhmap::evaluation {

cv::Mat RenderOverlay(const grid::OccupancyGrid& grid, const ReferenceCells& reference,
                      const std::vector<double>& edges_m, int cell_px) {
  if (grid.data.size() != reference.obstacle.size() || cell_px < 1) {
    throw std::invalid_argument("RenderOverlay: grid and reference differ, or cell_px < 1");
  }
  // Picture row from x (far at the top), picture column from y (left at the left).
  cv::Mat cells(grid.width, grid.height, CV_8UC3);
  for (int row = 0; row < grid.height; ++row) {
    for (int col = 0; col < grid.width; ++col) {
      const std::size_t i = grid.Index(col, row);
      const bool occupied = grid::IsShownOccupied(grid.data[i]);
      const bool obstacle = reference.obstacle[i] != 0;
      cv::Vec3b c = grid.data[i] == grid::kOccupancyUnknown ? kUnknownColour : kFreeColour;
      if (occupied && obstacle) {
        c = kBothColour;
      } else if (occupied) {
        c = kGridOnlyColour;
      } else if (obstacle) {
        c = kReferenceOnlyColour;
      }
      cells.at<cv::Vec3b>(grid.width - 1 - col, grid.height - 1 - row) = c;
    }
  }
  cv::Mat picture;
  cv::resize(cells, picture, cv::Size(), cell_px, cell_px, cv::INTER_NEAREST);
  for (const double x : edges_m) {
    const double cols = (x - grid.origin_x_m) / grid.resolution_m;
    if (cols <= 0.0 || cols >= grid.width) continue;
    const int y = static_cast<int>(std::lround((grid.width - cols) * cell_px));
    cv::line(picture, {0, y}, {picture.cols - 1, y}, cv::Scalar(255, 0, 0), 1);
  }
  return picture;
}

}  // namespace xhmap::evaluation
