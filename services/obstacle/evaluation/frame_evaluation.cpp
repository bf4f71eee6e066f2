#include "services/obstacle/evaluation/frame_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>

namespace xhmap::evaluation {
namespace {

// The pipeline's options and tilt for one disparity.
struct Setup {
  xh::PipelineOptions pipeline;
  geometry::RollPitch tilt;
  FrameFloor floor;
};

Setup SetUp(const cv::Mat& disparity, const xh::PipelineOptions& pipeline,
            const EvaluationOptions& options) {
  Setup s{pipeline, options.tilt, FrameFloor{}};
  if (options.floor_from_frame) {
    xh::FloorCalibrator calibrator(options.floor);
    calibrator.AddFrame(disparity);
    const xh::CalibrationResult r = calibrator.Finish(options.camera, geometry::RollPitch{});
    if (r.status == xh::CalibrationStatus::kOk) {
      const xh::FloorBand& b = r.calibration.band;
      const double horizon = b.base_row_px - b.increment_rows_per_px * b.reference_disparity_px;
      const double pitch = std::atan((options.camera.cy_px - horizon) / options.camera.focal_px);
      // The frame's floor is the band; a ground profile keeps it as its seed.
      if (s.pipeline.floor_mode != xh::FloorMode::kProfile) {
        s.pipeline.floor_mode = xh::FloorMode::kCalibrated;
      }
      s.pipeline.calibration = r.calibration;
      s.pipeline.calibration.pitch_rad = pitch;
      s.pipeline.camera_height_m =
          b.increment_rows_per_px * options.camera.baseline_m * std::cos(pitch);
      // Measured level: the pipeline turns the calibrated roll out of the frame.
      s.tilt = geometry::RollPitch{0.0, pitch};
      s.floor.from_frame = true;
    } else {
      s.floor.why_not = r.message;
    }
  }
  s.floor.camera_height_m = s.pipeline.camera_height_m;
  s.floor.pitch_rad = s.tilt.pitch_rad;
  return s;
}

grid::OccupancyGrid RunPipeline(const cv::Mat& disparity, const Setup& setup,
                                const EvaluationOptions& options) {
  xh::Pipeline p(setup.pipeline);
  // A ground profile measures the disparity noise on one frame for the
  // next: the frame is run twice, so that its band follows its own noise.
  if (setup.pipeline.floor_mode == xh::FloorMode::kProfile) {
    p.Process(disparity, options.camera, setup.tilt);
  }
  return p.Process(disparity, options.camera, setup.tilt).grid;
}

void AppendScore(const std::string& frame, const char* grid, const RangeScore& s,
                 std::string& out) {
  char line[200];
  std::snprintf(line, sizeof(line),
                "%s %-7s %2.0f-%2.0f m  precision %.3f (%d/%d)  recall %.3f (%d/%d)\n",
                frame.c_str(), grid, s.min_x_m, s.max_x_m, s.Precision(), s.supported, s.occupied,
                s.Recall(), s.recalled, s.reference);
  out += line;
}

}  // namespace

void ValidateEvaluationOptions(const EvaluationOptions& o) {
  if (!geometry::IsValid(o.camera)) {
    throw std::invalid_argument("evaluation: camera focal_px and baseline_m must be > 0");
  }
  if (o.floor_from_frame) xh::ValidateCalibrationOptions(o.floor);
  if (o.min_points < 1) throw std::invalid_argument("evaluation: min_points must be >= 1");
  if (o.tolerance_cells < 0) {
    throw std::invalid_argument("evaluation: tolerance_cells must be >= 0");
  }
  if (o.range_edges_m.size() < 2 ||
      std::adjacent_find(o.range_edges_m.begin(), o.range_edges_m.end(),
                         [](double a, double b) { return !(b > a); }) != o.range_edges_m.end()) {
    throw std::invalid_argument("evaluation: range_edges_m must be two or more increasing values");
  }
  if (!(o.plane.inlier_distance_m > 0.0) || !(o.plane.max_depth_m > 0.0) ||
      o.plane.iterations < 1) {
    throw std::invalid_argument(
        "evaluation: plane inlier_distance_m, max_depth_m must be > 0 and iterations >= 1");
  }
}

FrameEvaluation EvaluateFrame(const cv::Mat& matched, const cv::Mat& lidar,
                              const xh::PipelineOptions& pipeline,
                              const EvaluationOptions& options) {
  ValidateEvaluationOptions(options);
  if (matched.size() != lidar.size()) {
    throw std::invalid_argument("the matched and the LiDAR disparity differ in size");
  }
  FrameEvaluation e;
  const std::vector<ScenePoint> points = PointsFromDisparity(lidar, options.camera);
  const auto road = FitRoadPlane(points, options.plane);
  if (!road) throw std::invalid_argument("no road plane fits the LiDAR points");
  e.road = *road;
  const Setup matched_setup = SetUp(matched, pipeline, options);
  const Setup lidar_setup = SetUp(lidar, pipeline, options);
  e.matched_floor = matched_setup.floor;
  e.lidar_floor = lidar_setup.floor;
  xh::GroundProjection projection;
  projection.geometry = options.camera;
  projection.camera_height_m = matched_setup.pipeline.camera_height_m;
  projection.pitch_rad = matched_setup.tilt.pitch_rad;
  grid::GridLayout layout;
  layout.resolution_m = pipeline.grid.resolution_m;
  layout.width = pipeline.grid.width_cells;
  layout.height = pipeline.grid.height_cells;
  layout.origin_x_m = pipeline.grid.origin_x_m;
  layout.origin_y_m = pipeline.grid.origin_y_m;
  ReferenceOptions reference;
  reference.min_points = options.min_points;
  reference.min_height_m = pipeline.height_band.min_height_m;
  reference.max_height_m = pipeline.height_band.max_height_m;
  e.reference = MakeReferenceCells(points, e.road.plane, projection, layout, reference);
  e.matched_grid = RunPipeline(matched, matched_setup, options);
  e.lidar_grid = RunPipeline(lidar, lidar_setup, options);
  e.matched =
      ScoreGrid(e.matched_grid, e.reference, options.range_edges_m, options.tolerance_cells);
  e.lidar = ScoreGrid(e.lidar_grid, e.reference, options.range_edges_m, options.tolerance_cells);
  return e;
}

std::string FormatScores(const std::string& frame, const FrameEvaluation& evaluation) {
  std::string out;
  const Plane& road = evaluation.road.plane;
  char line[200];
  // Pitch of the road seen from the camera: nose down positive.
  std::snprintf(line, sizeof(line),
                "%s road plane: camera %.3f m above it, pitch %.2f deg, roll %.2f deg, "
                "%d of %d LiDAR points on it\n",
                frame.c_str(), road.offset_m,
                std::atan2(-road.normal.z(), -road.normal.y()) * 180.0 / M_PI,
                std::atan2(road.normal.x(), -road.normal.y()) * 180.0 / M_PI,
                evaluation.road.inliers, evaluation.road.candidates);
  out += line;
  for (const auto& [name, bins, floor] :
       {std::tuple{"matched", &evaluation.matched, &evaluation.matched_floor},
        std::tuple{"lidar", &evaluation.lidar, &evaluation.lidar_floor}}) {
    std::snprintf(line, sizeof(line), "%s %-7s floor %s: camera %.3f m, pitch %.2f deg",
                  frame.c_str(), name, floor->from_frame ? "from the frame" : "of the pipeline",
                  floor->camera_height_m, floor->pitch_rad * 180.0 / M_PI);
    out += line;
    out += floor->from_frame ? "\n" : " (" + floor->why_not + ")\n";
    for (const RangeScore& s : *bins) AppendScore(frame, name, s, out);
    if (bins->size() > 1) AppendScore(frame, name, Total(*bins), out);
  }
  return out;
}

}  // namespace xhmap::evaluation
