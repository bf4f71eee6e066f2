#ifndef XHMAP_EVALUATION_ROAD_PLANE_H_
#define XHMAP_EVALUATION_ROAD_PLANE_H_

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "services/common/geometry/stereo_camera.h"

namespace xhmap::evaluation {

// One pixel of a disparity image as a 3D point in the left camera's optical
// frame (x right, y down, z forward) by Thales: Z = fB/d, X = (u - cx)Z/f,
// Y = (v - cy)Z/f.
struct ScenePoint {
  double u_px = 0.0;
  double v_px = 0.0;
  double disparity_px = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
};

// Every pixel of a CV_32FC1 disparity [px] with a positive finite value.
std::vector<ScenePoint> PointsFromDisparity(const cv::Mat& disparity,
                                            const geometry::StereoIntrinsics& camera);

// A plane with its normal pointing up (away from the road, towards the
// camera's side): HeightOf(p) = normal . p + offset_m [m] above it.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d(0.0, -1.0, 0.0);  // unit
  double offset_m = 0.0;  // the camera's height above the plane [m]
  double HeightOf(const Eigen::Vector3d& p) const { return normal.dot(p) + offset_m; }
};

struct PlaneFitOptions {
  double inlier_distance_m = 0.10;  // [m] RANSAC consensus distance
  double max_depth_m = 30.0;        // [m] only points nearer than this take part
  int iterations = 300;
  std::uint32_t seed = 1;  // the same points give the same plane
};

struct PlaneFit {
  Plane plane;
  int inliers = 0;     // points within inlier_distance_m of the refined plane
  int candidates = 0;  // points that took part
};

// RANSAC over triples of points nearer than max_depth_m, then a least-squares
// refit to the best triple's inliers. The plane is oriented so that the
// camera (the origin) is above it. Nothing when fewer than three points take
// part or no triple spans a plane. Throws std::invalid_argument for
// unusable options.
std::optional<PlaneFit> FitRoadPlane(const std::vector<ScenePoint>& points,
                                     const PlaneFitOptions& options);

}  // namespace xhmap::evaluation

#endif  // XHMAP_EVALUATION_ROAD_PLANE_H_
