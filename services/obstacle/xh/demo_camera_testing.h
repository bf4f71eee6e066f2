#ifndef XHMAP_XH_DEMO_CAMERA_TESTING_H_
#define XHMAP_XH_DEMO_CAMERA_TESTING_H_

// Test support only: the demo camera the XH tests share.

#include <cmath>

#include "services/obstacle/xh/floor_removal.h"
#include "services/obstacle/xh/xh_types.h"

namespace xhmap::xh {

// 640x480, f = 486 px, B = 0.12 m, principal point (319.5, 239.5).
inline FrameGeometry DemoGeometry() { return FrameGeometry{486.0, 0.12, 319.5, 239.5}; }

// The floor band of that camera 0.6 m above a flat floor, pitched 0.1 rad,
// written out from v = cy - f tan(pitch) + d h / (B cos(pitch)) rather than
// taken from the library, referenced at d = 9 px.
inline FloorBand DemoFloorBand(double spread_rows = 6.0) {
  const FrameGeometry g = DemoGeometry();
  FloorBand b;
  b.reference_disparity_px = 9.0;
  b.increment_rows_per_px = 0.6 / (g.baseline_m * std::cos(0.1));
  b.base_row_px = g.cy_px - g.focal_px * std::tan(0.1) + 9.0 * b.increment_rows_per_px;
  b.spread_rows = spread_rows;
  return b;
}

}  // namespace xhmap::xh

#endif  // XHMAP_XH_DEMO_CAMERA_TESTING_H_
