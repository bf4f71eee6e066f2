#ifndef XHMAP_XH_DEMO_CAMERA_TESTING_H_
#define XHMAP_XH_DEMO_CAMERA_TESTING_H_

// Test support only: the demo camera the XH tests share.

#include <cmath>
#include <cstdint>

#include <opencv2/core.hpp>

#include "services/obstacle/xh/floor_removal.h"
#include "services/obstacle/xh/xh_types.h"

namespace xhmap::xh {

// 640x480, f = 486 px, B = 0.12 m, principal point (319.5, 239.5).
inline geometry::StereoIntrinsics DemoGeometry() {
  return geometry::StereoIntrinsics{486.0, 0.12, 319.5, 239.5};
}

// The floor band of that camera 0.6 m above a flat floor, pitched 0.1 rad,
// written out from v = cy - f tan(pitch) + d h / (B cos(pitch)) rather than
// taken from the library, referenced at d = 9 px.
inline FloorBand DemoFloorBand(double spread_rows = 6.0) {
  const geometry::StereoIntrinsics g = DemoGeometry();
  FloorBand b;
  b.reference_disparity_px = 9.0;
  b.increment_rows_per_px = 0.6 / (g.baseline_m * std::cos(0.1));
  b.base_row_px = g.cy_px - g.focal_px * std::tan(0.1) + 9.0 * b.increment_rows_per_px;
  b.spread_rows = spread_rows;
  return b;
}

// 'frame' (32FC1) as a disparity map of 'type': itself for CV_32FC1,
// rounded to 8 bits (and saturated) for CV_8UC1.
inline cv::Mat AsDisparityType(const cv::Mat& frame, int type) {
  if (type != CV_8UC1) return frame;
  cv::Mat b;
  frame.convertTo(b, CV_8U);
  return b;
}

// A 640x480 frame of the demo camera 0.6 m above a flat floor, pitched 0.1
// rad (optionally with a wall standing on it), with disparity noise and
// dropouts; 8-bit frames are rounded.
inline cv::Mat DemoFloorFrame(std::uint64_t seed, int type, bool wall = false, double sigma = 0.3) {
  const geometry::StereoIntrinsics g = DemoGeometry();
  cv::RNG rng(seed);
  cv::Mat f(480, 640, CV_32FC1);
  const double wall_d = 11.0;
  for (int v = 0; v < 480; ++v) {
    const double s = g.baseline_m * ((v - g.cy_px) * std::cos(0.1) + g.focal_px * std::sin(0.1));
    const double floor_d = s / 0.6;
    float* row = f.ptr<float>(v);
    for (int u = 0; u < 640; ++u) {
      double d = floor_d > 0.0 ? floor_d : 0.0;
      if (wall && u < 600 && v >= 50 && floor_d < wall_d) d = wall_d;
      if (d > 0.0) d += rng.gaussian(sigma);
      if (rng.uniform(0.0, 1.0) < 0.05) d = 0.0;
      row[u] = static_cast<float>(d);
    }
  }
  return AsDisparityType(f, type);
}

// The demo floor (floor noise 0.2 px) with one block 2.4 m ahead right of
// the axis: columns 400-479, rows 150-299 at d = 24.3 px, with noise
// 'block_sigma' [px] when > 0.
inline cv::Mat DemoBlockFrame(int type, double block_sigma) {
  cv::RNG rng(3);
  const FloorBand floor = DemoFloorBand();
  cv::Mat f(480, 640, CV_32FC1);
  for (int v = 0; v < 480; ++v) {
    const double floor_d = FloorDisparityAtRow(floor, v);
    for (int u = 0; u < 640; ++u) {
      double d = floor_d > 0.0 ? floor_d + rng.gaussian(0.2) : 0.0;
      if (u >= 400 && u < 480 && v >= 150 && v < 300) {
        d = 24.3 + (block_sigma > 0.0 ? rng.gaussian(block_sigma) : 0.0);
      }
      f.at<float>(v, u) = static_cast<float>(d);
    }
  }
  return AsDisparityType(f, type);
}

}  // namespace xhmap::xh

#endif  // XHMAP_XH_DEMO_CAMERA_TESTING_H_
