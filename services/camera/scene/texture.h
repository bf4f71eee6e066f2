#ifndef XHMAP_SCENE_TEXTURE_H_
#define XHMAP_SCENE_TEXTURE_H_

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "services/camera/scene/ray_cast.h"

namespace xhmap::scene {

// The grey images of a scene: a band-limited procedural texture on every
// surface, the same in both views, so that block matching finds the
// disparity.

// Smoothly interpolated lattice noise in [0, 1) with unit cells.
double ValueNoise(double x, double y, std::uint32_t seed);

// Multi-scale texture of a surface point given in surface coordinates
// (sx, sy) [m], seen with a pixel footprint of 'footprint_m' [m]. Octaves
// finer than about two pixel footprints fade out so that both views sample
// the same band-limited pattern; the result is contrast-stretched to roughly
// [0, 1].
double Texture(double sx, double sy, std::uint32_t seed, double footprint_m);

// The CV_8UC1 image of one camera from its ray-cast 'depth' and 'label'
// (see Cast): each surface (floor, step face, box face, cylinder side or cap)
// has its own texture seed and brightness; kLabelNone is sky grey. Rows are
// shaded in parallel; the result does not depend on the number of threads.
void Shade(const View& view, const Floor& floor, const std::vector<Body>& bodies,
           const cv::Mat& depth, const cv::Mat& label, double focal_px, cv::Mat& image);

}  // namespace xhmap::scene

#endif  // XHMAP_SCENE_TEXTURE_H_
