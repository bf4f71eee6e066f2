#ifndef XHMAP_SCENE_SCENE_TESTING_H_
#define XHMAP_SCENE_SCENE_TESTING_H_

// Test support only: scenes and frame accessors the scene tests share.

#include <cstdint>

#include <opencv2/core.hpp>

#include "services/camera/scene/scene.h"

namespace xhmap::scene::testing {

// The demo camera (640x480, f = 486 px, B = 0.12 m, principal point
// (319.5, 239.5)) 0.6 m above the floor, no noise, no obstacles, range 20 m.
SceneOptions DemoCameraScene(double pitch_rad = 0.0, double roll_rad = 0.0);

// A box of size (sx, sy, sz) [m] centred on (x, y) [m], turned by 'yaw_rad'.
Box MakeBox(double x, double y, double sx, double sy, double sz, double yaw_rad = 0.0);

// A cylinder of radius 'r' and height 'h' [m] on (x, y) [m].
Cylinder MakeCylinder(double x, double y, double r, double h);

// Ground truth of the floor's shape: true when within 'within_m' of 'x'
// along x, i.e. on [x - within_m, x + within_m], the ground has a step (a
// segment with step_m != 0, or the drop-off at end_x_m) or a segment whose
// |slope_rad| exceeds 'slope_limit_rad'. The cross slope is not counted; the
// ground ends at end_x_m, so nothing beyond it is. 'y' is where the query is
// made (the floor's shape along x does not depend on it).
bool IsGroundSteeperThan(const GroundOptions& ground, double x, double y, double slope_limit_rad,
                         double within_m);

// Distance [m] from (x, y) in base_link to the obstacle's axis-aligned
// footprint (0 inside it).
double DistanceToFootprint(const GroundTruthObstacle& obstacle, double x, double y);

// f * B [px m]: disparity = Fb / depth.
double Fb(const SceneOptions& options);

std::uint16_t LabelAt(const Frame& frame, int u, int v);
float DispAt(const Frame& frame, int u, int v);

// Bilinear sample of a CV_32FC1 or CV_8UC1 image at (u, v).
double Bilinear(const cv::Mat& image, double u, double v);

}  // namespace xhmap::scene::testing

#endif  // XHMAP_SCENE_SCENE_TESTING_H_
