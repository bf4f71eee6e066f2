#include "services/obstacle/evaluation/frame_evaluation.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace xhmap::evaluation {
namespace {

grid::OccupancyGrid RunPipeline(const cv::Mat& disparity, const xh::PipelineOptions& pipeline,
                                const EvaluationOptions& options) {
  xh::Pipeline p(pipeline);
  return p.Process(disparity, options.camera, options.tilt).grid;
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
  xh::GroundProjection projection;
  projection.geometry = options.camera;
  projection.camera_height_m = pipeline.camera_height_m;
  projection.pitch_rad = options.tilt.pitch_rad;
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
  e.matched_grid = RunPipeline(matched, pipeline, options);
  e.lidar_grid = RunPipeline(lidar, pipeline, options);
  e.matched =
      ScoreGrid(e.matched_grid, e.reference, options.range_edges_m, options.tolerance_cells);
  e.lidar = ScoreGrid(e.lidar_grid, e.reference, options.range_edges_m, options.tolerance_cells);
  return e;
}

std::string FormatScores(const std::string& frame, const FrameEvaluation& evaluation) {
  std::string out;
  for (const auto& [name, bins] :
       {std::pair{"matched", &evaluation.matched}, std::pair{"lidar", &evaluation.lidar}}) {
    for (const RangeScore& s : *bins) AppendScore(frame, name, s, out);
    if (bins->size() > 1) AppendScore(frame, name, Total(*bins), out);
  }
  return out;
}

}  // namespace xhmap::evaluation
