#ifndef XHMAP_PICTURES_DISC_MAP_H_
#define XHMAP_PICTURES_DISC_MAP_H_

#include <opencv2/core.hpp>

#include "services/common/grid/xh_map.h"

namespace xhmap::pictures {

// The paper's grey-level obstacle map (section 4.2): seen from above, one
// filled disc per XH-map cell with a count q > 0, of diameter D = q c,
// centred at the cell's (X, Z) = ((u - cx) Z / f, f B / d) for the band's
// centre column u and the bin's centre disparity d.
struct DiscMapOptions {
  double scale_px_per_count = 0.5;  // c [px per pixel counted]
  double max_diameter_px = 40.0;    // D is clamped to this [px]
  double resolution_m = 0.02;       // [m] per picture pixel
  double width_m = 8.0;             // across, X in [-width / 2, width / 2) [m]
  double depth_m = 6.0;             // ahead, Z in [0, depth) [m]
};

// Throws std::invalid_argument naming the first unusable value.
void ValidateDiscMapOptions(const DiscMapOptions& options);

// What the picture needs of the camera.
struct DiscCamera {
  double focal_px = 0.0;
  double baseline_m = 0.0;
  double cx_px = 0.0;
};

// Picture size [px]: width across, height ahead.
cv::Size DiscMapSize(const DiscMapOptions& options);

// Where (X, Z) [m] falls in the picture, in continuous pixel coordinates
// (pixel (c, r) covers [c, c + 1) x [r, r + 1)): the camera at the bottom
// centre, X to the right, Z up.
cv::Point2d DiscMapPoint(const DiscMapOptions& options, double x_m, double z_m);

// Draws the map into 'out' (CV_8UC1, DiscMapSize; reallocated only when
// the size changes): background kDiscMapEmpty, discs kDiscMapDisc. A pixel
// is in a disc when its centre lies within D / 2 of the disc's centre.
// Discs off the picture are cut at its border.
inline constexpr unsigned char kDiscMapEmpty = 255;
inline constexpr unsigned char kDiscMapDisc = 0;
void RenderDiscMap(const grid::XhMap& map, const DiscCamera& camera, const DiscMapOptions& options,
                   cv::Mat& out);

}  // namespace xhmap::pictures

#endif  // XHMAP_PICTURES_DISC_MAP_H_
