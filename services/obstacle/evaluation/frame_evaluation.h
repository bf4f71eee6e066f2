#ifndef XHMAP_EVALUATION_FRAME_EVALUATION_H_
#define XHMAP_EVALUATION_FRAME_EVALUATION_H_

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "services/common/geometry/roll_pitch.h"
#include "services/common/geometry/stereo_camera.h"
#include "services/obstacle/evaluation/grid_score.h"
#include "services/obstacle/evaluation/road_plane.h"
#include "services/obstacle/xh/floor_calibration.h"
#include "services/obstacle/xh/pipeline.h"

namespace xhmap::evaluation {

// How a frame is scored against its LiDAR disparity.
struct EvaluationOptions {
  geometry::StereoIntrinsics camera;  // of the rectified pair and its LiDAR disparity
  geometry::RollPitch tilt;           // given to the pipeline unless floor_from_frame
  // Calibrate the floor band, pitch and camera height from each disparity
  // itself (FloorCalibrator on that one frame) instead of the pipeline's.
  bool floor_from_frame = true;
  xh::CalibrationOptions floor;
  PlaneFitOptions plane;
  int min_points = 3;                                  // LiDAR points of a reference obstacle cell
  std::vector<double> range_edges_m{0.0, 10.0, 20.0};  // [m] along x
  int tolerance_cells = 0;                             // see ScoreGrid
};

// Throws std::invalid_argument naming the first unusable value.
void ValidateEvaluationOptions(const EvaluationOptions& options);

// The floor a grid was made with.
struct FrameFloor {
  bool from_frame = false;  // calibrated from the disparity (else the pipeline's own)
  std::string why_not;      // the calibrator's reason when not from the frame
  double camera_height_m = 0.0;
  double pitch_rad = 0.0;
};

struct FrameEvaluation {
  PlaneFit road;                     // fitted to the LiDAR points
  ReferenceCells reference;          // with the pipeline's height band limits
  grid::OccupancyGrid matched_grid;  // the pipeline on the matched disparity
  grid::OccupancyGrid lidar_grid;    // the pipeline on the LiDAR disparity
  FrameFloor matched_floor;
  FrameFloor lidar_floor;
  std::vector<RangeScore> matched;  // per range bin
  std::vector<RangeScore> lidar;
};

// Fits the road plane to 'lidar' (CV_32FC1 [px], 0 unknown), runs a fresh
// pipeline on each disparity (with the floor calibrated from that disparity
// when floor_from_frame: pitch from the band's horizon, camera height from
// its increment h = increment B cos(pitch); the pipeline's floor when the
// frame shows no floor line), builds the reference cells where the matched
// grid places evidence and scores both grids. Throws std::invalid_argument when the sizes differ,
// the pipeline refuses a frame, or no road plane fits.
FrameEvaluation EvaluateFrame(const cv::Mat& matched, const cv::Mat& lidar,
                              const xh::PipelineOptions& pipeline,
                              const EvaluationOptions& options);

// One line per grid and range bin, then the bins' total:
//   "<frame> matched  0-10 m  precision 0.950 (38/40)  recall 0.844 (38/45)"
std::string FormatScores(const std::string& frame, const FrameEvaluation& evaluation);

}  // namespace xhmap::evaluation

#endif  // XHMAP_EVALUATION_FRAME_EVALUATION_H_
