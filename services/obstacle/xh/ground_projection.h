#ifndef XHMAP_XH_GROUND_PROJECTION_H_
#define XHMAP_XH_GROUND_PROJECTION_H_

#include <cmath>

#include "services/obstacle/xh/xh_types.h"

namespace xhmap::xh {

// Maps image column and optical depth to base_link (REP-103: x forward,
// y left, z up; origin on the floor below the camera) and back. Camera
// optical x (right) is -y. The XH-map has no heights left, so a cell's
// evidence is placed at half the camera height: a point at optical depth Z
// and height z lies at x = Z / cos(theta) - (h - z) tan(theta).
struct GroundProjection {
  geometry::StereoIntrinsics geometry;
  double camera_height_m = 0.6;  // [m]
  double pitch_rad = 0.0;        // [rad] nose down positive

  double EvidenceDrop() const { return 0.5 * camera_height_m * std::tan(pitch_rad); }

  // Column u [px] and optical depth Z [m] to base_link (x, y) [m].
  void ToBase(double u_px, double depth_m, double& x_m, double& y_m) const {
    x_m = depth_m / std::cos(pitch_rad) - EvidenceDrop();
    y_m = -LateralFromColumn(geometry, u_px, depth_m);
  }

  // base_link (x, y) to column and depth; false when the point is not in
  // front of the camera.
  bool FromBase(double x_m, double y_m, double& u_px, double& depth_m) const {
    depth_m = (x_m + EvidenceDrop()) * std::cos(pitch_rad);
    if (!(depth_m > 0.0)) return false;
    u_px = geometry.cx_px - geometry.focal_px * y_m / depth_m;
    return true;
  }
};

}  // namespace xhmap::xh

#endif  // XHMAP_XH_GROUND_PROJECTION_H_
