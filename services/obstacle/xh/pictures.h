#ifndef XHMAP_XH_PICTURES_H_
#define XHMAP_XH_PICTURES_H_

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "services/obstacle/xh/floor_calibration.h"
#include "services/obstacle/xh/obstacle_extraction.h"
#include "services/obstacle/xh/occupancy_grid.h"
#include "services/obstacle/xh/reference_xh_stage.h"
#include "services/obstacle/xh/xh_map.h"
#include "services/obstacle/xh/xh_stage.h"

namespace xhmap::xh {

// Pictures for people: BGR images with borders, axes and legends.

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
// white, unknown grey, occupied from orange (65) to black (100); metre
// lines are drawn. Detections are blue circles of their width with their
// distance; tracks green circles with their id and an arrow to where they
// will be in one second. 'cell_px' is the size of one cell on screen.
cv::Mat RenderOccupancyGrid(const OccupancyGrid& grid, const std::vector<Detection>& detections,
                            int cell_px = 6, const std::vector<TrackMark>& tracks = {});

// The XH-map as a heat map: bands left to right, bins with the nearest at
// the bottom; colour is log(1 + count); floor-only cells are outlined.
cv::Mat RenderXhMap(const XhMap& map, int cell_px = 18);

// The compensated disparity in colour (near = red) with the removed floor
// in magenta, pixels removed by the metric band light grey, and the skipped
// top rows darkened. Needs the images of a ReferenceXhStage run.
cv::Mat RenderFloorOverlay(const ReferenceXhStage& stage, const XhStageParams& params,
                           double max_disparity_px);

// The v-disparity image (rows x levels, log counts) with the level peaks
// (inliers green, outliers red), the fitted line and its band.
cv::Mat RenderVDisparity(const VDisparity& vdisparity, const CalibrationResult& result,
                         int level_px = 4);

// Writes a PNG; throws std::runtime_error naming the file on failure.
void WritePng(const std::string& path, const cv::Mat& image);

}  // namespace xhmap::xh

#endif  // XHMAP_XH_PICTURES_H_
