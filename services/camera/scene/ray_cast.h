#ifndef XHMAP_SCENE_RAY_CAST_H_
#define XHMAP_SCENE_RAY_CAST_H_

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "services/camera/scene/floor.h"
#include "services/camera/scene/scene.h"
#include "services/common/geometry/stereo_camera.h"

namespace xhmap::scene {

// Ray casting of the scene geometry: which surface, at which depth, each
// pixel of one camera sees.

// The rays of one camera: the ray through pixel (u, v) is
// origin + t * (d0 + u * du + v * dv), and t is the depth along the optical
// axis because the optical-frame direction is ((u - cx) / f, (v - cy) / f, 1).
struct View {
  Eigen::Vector3d origin;
  Eigen::Vector3d d0;
  Eigen::Vector3d du;
  Eigen::Vector3d dv;
  Eigen::Matrix3d base_to_optical;

  Eigen::Vector3d Direction(int u, int v) const { return d0 + double(u) * du + double(v) * dv; }
};

// The rays of a camera with the intrinsics 'c', the rotation from its optical
// frame to base_link and its optical centre 'origin' in base_link [m].
View MakeView(const geometry::StereoCamera& c, const Eigen::Matrix3d& optical_to_base,
              const Eigen::Vector3d& origin);

// An obstacle at the frame time.
struct Body {
  enum class Kind { kBox, kCylinder };
  Kind kind = Kind::kBox;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // [m]
  double cos_yaw = 1.0;
  double sin_yaw = 0.0;
  double half_x = 0.0;  // [m] box half extents, or the cylinder radius
  double half_y = 0.0;
  double base = 0.0;    // [m] base height: the floor under the centre
  double height = 0.0;  // [m] from the base to the top

  double top() const { return base + height; }

  // Base_link xy offset from the centre, expressed in the body's frame.
  Eigen::Vector2d ToLocal(double x, double y) const {
    const double dx = x - center.x();
    const double dy = y - center.y();
    return {cos_yaw * dx + sin_yaw * dy, -sin_yaw * dx + cos_yaw * dy};
  }
};

// The obstacles of 'options' at 'time_s', boxes first, then cylinders (so
// body i has label kLabelObstacleBase + i).
std::vector<Body> BodiesAt(const SceneOptions& options, double time_s);

// Entry parameter t > 0 of the ray origin + t * direction into the body
// between its base and top (a box, or a cylinder's side or top cap), or +inf
// when the ray misses it. A camera inside a box sees nothing of it.
double Intersect(const Body& body, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction);

// Pixel rectangle (inclusive) that contains the projection of a body, from
// the eight corners of its bounding prism; the whole image when a corner is
// near or behind the camera plane, nothing when all are behind it. Empty when
// left > right or top > bottom.
struct PixelRect {
  int left = 0;
  int top = 0;
  int right = -1;
  int bottom = -1;
};

PixelRect ScreenRect(const Body& body, const View& view, const geometry::StereoCamera& c);

// Ray casts one camera: 'depth' (CV_32FC1, ray parameter = optical depth [m],
// +inf where nothing is hit) and 'label' (CV_16UC1) of the nearest surface at
// any distance.
void Cast(const View& view, const Floor& floor, const std::vector<Body>& bodies,
          const geometry::StereoCamera& c, cv::Mat& depth, cv::Mat& label);

}  // namespace xhmap::scene

#endif  // XHMAP_SCENE_RAY_CAST_H_
