#ifndef XHMAP_XH_XH_TYPES_H_
#define XHMAP_XH_XH_TYPES_H_

#include <cmath>
#include <limits>

namespace xhmap::xh {

// Intrinsics of one rectified disparity frame. Each DisparityImage carries
// f and B, so these come with every frame rather than from configuration.
struct FrameGeometry {
  double focal_px = 486.0;   // [px]
  double baseline_m = 0.12;  // [m]
  double cx_px = 319.5;      // [px] principal point column
  double cy_px = 239.5;      // [px] principal point row
};

// True when f and B are positive and all values finite.
inline bool IsValid(const FrameGeometry& g) {
  return std::isfinite(g.focal_px) && g.focal_px > 0.0 && std::isfinite(g.baseline_m) &&
         g.baseline_m > 0.0 && std::isfinite(g.cx_px) && std::isfinite(g.cy_px);
}

// Orientation of the camera rig relative to the floor, with the sign
// conventions of geometry::CameraMounting: roll positive = left side up,
// pitch positive = nose down.
struct Tilt {
  double roll_rad = 0.0;   // [rad]
  double pitch_rad = 0.0;  // [rad]
};

// Closed interval of disparities [px]; empty when lo > hi.
struct DisparityInterval {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();

  static DisparityInterval All() {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  static DisparityInterval Empty() { return {}; }
  bool empty() const { return !(lo <= hi); }
  bool Contains(double d) const { return d >= lo && d <= hi; }
};

inline DisparityInterval Intersect(const DisparityInterval& a, const DisparityInterval& b) {
  return {a.lo > b.lo ? a.lo : b.lo, a.hi < b.hi ? a.hi : b.hi};
}

// Thales: Z = f B / d [m] along the optical axis; d > 0.
inline double DepthFromDisparity(const FrameGeometry& g, double disparity_px) {
  return g.focal_px * g.baseline_m / disparity_px;
}

// X = (u - cx) Z / f [m], positive to the right of the optical axis.
inline double LateralFromColumn(const FrameGeometry& g, double u_px, double depth_m) {
  return (u_px - g.cx_px) * depth_m / g.focal_px;
}

}  // namespace xhmap::xh

#endif  // XHMAP_XH_XH_TYPES_H_
