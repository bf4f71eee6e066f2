#ifndef XHMAP_OBSTACLE_DETECT_OUTPUT_H_
#define XHMAP_OBSTACLE_DETECT_OUTPUT_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "services/obstacle/tracking/tracker.h"
#include "services/obstacle/xh/obstacle_extraction.h"

// What xhmap-detect writes per frame: picture file names and one row per
// obstacle (a detection of the frame or a confirmed track).
namespace xhmap::obstacle {

enum class RowFormat {
  kCsv,   // a header line, then one comma-separated row per obstacle
  kJson,  // JSON lines: one object per obstacle
};

enum class RowKind {
  kDetection,  // found in this frame by the XH-map extraction; id counts from 1 per frame
  kTrack,      // a confirmed track of the UKF tracker; id is the track's
};

// One obstacle in base_link (x forward, y left) [m].
struct ObstacleRow {
  std::size_t frame = 0;
  RowKind kind = RowKind::kDetection;
  std::uint64_t id = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double width_m = 0.0;  // across, along y
  double depth_m = 0.0;  // along x
  // Position covariance [m^2]; tracks only.
  bool has_covariance = false;
  double cov_xx_m2 = 0.0;
  double cov_xy_m2 = 0.0;
  double cov_yy_m2 = 0.0;
};

// Name of the rows file in the output folder: obstacles.csv or
// obstacles.jsonl.
std::string RowsFileName(RowFormat format);

// The first line of a CSV file (with its newline); empty for JSON lines.
std::string RowsHeader(RowFormat format);

// One row with its newline. Numbers that are not finite are empty fields in
// CSV and null in JSON; a row without covariance leaves its fields empty
// (CSV) or sets "covariance_m2" to null (JSON).
std::string FormatRow(const ObstacleRow& row, RowFormat format);

// The rows of one frame: its detections in the extraction's order (nearest
// first), then its confirmed tracks in id order.
std::vector<ObstacleRow> FrameRows(std::size_t frame, const std::vector<xh::Detection>& detections,
                                   const std::vector<tracking::TrackedObstacle>& tracks);

// The files of frame 'frame' in 'dir': the pictures frame_NNNNNN_grid.png,
// frame_NNNNNN_xhmap.png and frame_NNNNNN_floor.png, and the grid's cells
// frame_NNNNNN_cells.pgm (six digits at least).
struct FramePicturePaths {
  std::string grid;
  std::string xhmap;
  std::string floor;
  std::string cells;
};
FramePicturePaths PicturePaths(const std::string& dir, std::size_t frame);

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_DETECT_OUTPUT_H_
