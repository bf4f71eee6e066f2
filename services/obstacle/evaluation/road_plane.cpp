#include "services/obstacle/evaluation/road_plane.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace xhmap::evaluation {
namespace {

// The plane through three points, oriented with the origin above it;
// nothing when they are (nearly) collinear.
std::optional<Plane> PlaneThrough(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double norm = n.norm();
  if (!(norm > 1e-9)) return std::nullopt;
  Plane p;
  p.normal = n / norm;
  p.offset_m = -p.normal.dot(a);
  if (p.offset_m < 0.0) {
    p.normal = -p.normal;
    p.offset_m = -p.offset_m;
  }
  return p;
}

int CountInliers(const std::vector<const Eigen::Vector3d*>& points, const Plane& plane,
                 double distance_m) {
  int n = 0;
  for (const Eigen::Vector3d* p : points) n += std::abs(plane.HeightOf(*p)) <= distance_m;
  return n;
}

}  // namespace

std::vector<ScenePoint> PointsFromDisparity(const cv::Mat& disparity,
                                            const geometry::StereoIntrinsics& camera) {
  if (disparity.type() != CV_32FC1) {
    throw std::invalid_argument("PointsFromDisparity: disparity must be CV_32FC1");
  }
  const double fb = camera.focal_px * camera.baseline_m;
  std::vector<ScenePoint> points;
  for (int v = 0; v < disparity.rows; ++v) {
    const float* row = disparity.ptr<float>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      const double d = row[u];
      if (!(d > 0.0) || !std::isfinite(d)) continue;
      ScenePoint p;
      p.u_px = u;
      p.v_px = v;
      p.disparity_px = d;
      const double z = fb / d;
      p.position_m = Eigen::Vector3d((u - camera.cx_px) * z / camera.focal_px,
                                     (v - camera.cy_px) * z / camera.focal_px, z);
      points.push_back(p);
    }
  }
  return points;
}

std::optional<PlaneFit> FitRoadPlane(const std::vector<ScenePoint>& points,
                                     const PlaneFitOptions& options) {
  if (!(options.inlier_distance_m > 0.0) || !(options.max_depth_m > 0.0) ||
      options.iterations < 1) {
    throw std::invalid_argument(
        "FitRoadPlane: inlier distance and depth must be > 0, iterations >= 1");
  }
  std::vector<const Eigen::Vector3d*> near;
  for (const ScenePoint& p : points) {
    if (p.position_m.z() <= options.max_depth_m) near.push_back(&p.position_m);
  }
  if (near.size() < 3) return std::nullopt;
  std::mt19937 random(options.seed);
  std::uniform_int_distribution<std::size_t> pick(0, near.size() - 1);
  std::optional<Plane> best;
  int best_inliers = 0;
  for (int i = 0; i < options.iterations; ++i) {
    const auto plane = PlaneThrough(*near[pick(random)], *near[pick(random)], *near[pick(random)]);
    if (!plane) continue;
    const int inliers = CountInliers(near, *plane, options.inlier_distance_m);
    if (inliers > best_inliers) {
      best_inliers = inliers;
      best = plane;
    }
  }
  if (!best) return std::nullopt;
  // Least squares on the inliers: the normal is the covariance's weakest axis.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n = 0;
  for (const Eigen::Vector3d* p : near) {
    if (std::abs(best->HeightOf(*p)) <= options.inlier_distance_m) {
      mean += *p;
      ++n;
    }
  }
  mean /= n;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d* p : near) {
    if (std::abs(best->HeightOf(*p)) <= options.inlier_distance_m) {
      const Eigen::Vector3d q = *p - mean;
      scatter += q * q.transpose();
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  Plane refined;
  refined.normal = solver.eigenvectors().col(0).normalized();
  refined.offset_m = -refined.normal.dot(mean);
  if (refined.offset_m < 0.0) {
    refined.normal = -refined.normal;
    refined.offset_m = -refined.offset_m;
  }
  PlaneFit fit;
  fit.plane = refined;
  fit.inliers = CountInliers(near, refined, options.inlier_distance_m);
  fit.candidates = static_cast<int>(near.size());
  return fit;
}

}  // namespace xhmap::evaluation
