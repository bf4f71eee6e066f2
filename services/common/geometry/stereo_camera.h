#ifndef XHMAP_GEOMETRY_STEREO_CAMERA_H_
#define XHMAP_GEOMETRY_STEREO_CAMERA_H_

#include <cmath>

namespace xhmap::geometry {

// Intrinsics of a rectified stereo pair, left camera as reference: what
// Thales needs. Optical frame: x right, y down, z forward. Image coordinates
// (u, v) with u along columns and v along rows, origin at the top-left pixel
// centre. Each DisparityImage carries f and B, so the obstacle service gets
// these with every frame rather than from configuration.
struct StereoIntrinsics {
  double focal_px = 486.0;   // [px]
  double baseline_m = 0.12;  // [m]
  double cx_px = 319.5;      // [px] principal point column
  double cy_px = 239.5;      // [px] principal point row
};

// True when f and B are positive and all values finite.
inline bool IsValid(const StereoIntrinsics& c) {
  return std::isfinite(c.focal_px) && c.focal_px > 0.0 && std::isfinite(c.baseline_m) &&
         c.baseline_m > 0.0 && std::isfinite(c.cx_px) && std::isfinite(c.cy_px);
}

// A stereo camera: its intrinsics and the size of its rectified images.
struct StereoCamera : StereoIntrinsics {
  int width = 640;   // [px]
  int height = 480;  // [px]
};

// Thales: Z = f B / d [m] along the optical axis; d must be positive.
inline double DepthFromDisparity(const StereoIntrinsics& c, double disparity_px) {
  return c.focal_px * c.baseline_m / disparity_px;
}

inline double DisparityFromDepth(const StereoIntrinsics& c, double depth_m) {
  return c.focal_px * c.baseline_m / depth_m;
}

// X = (u - cx) Z / f [m], to the right of the optical axis.
inline double LateralFromColumn(const StereoIntrinsics& c, double u_px, double depth_m) {
  return (u_px - c.cx_px) * depth_m / c.focal_px;
}

// Y = (v - cy) Z / f [m], below the optical axis.
inline double VerticalFromRow(const StereoIntrinsics& c, double v_px, double depth_m) {
  return (v_px - c.cy_px) * depth_m / c.focal_px;
}

// Mounting of the camera on the robot. base_link follows REP-103 (x forward,
// y left, z up) with its origin on the floor below the camera.
// Roll is a right-handed rotation about x (positive: left side up), pitch a
// right-handed rotation about y (positive: nose down, the optical axis
// tilts toward the floor), the same angles a sensor_msgs/Imu orientation
// gives for the robot body.
struct CameraMounting {
  double height_m = 0.5;   // [m] optical centre above the floor
  double pitch_rad = 0.0;  // [rad]
  double roll_rad = 0.0;   // [rad]
};

}  // namespace xhmap::geometry

#endif  // XHMAP_GEOMETRY_STEREO_CAMERA_H_
