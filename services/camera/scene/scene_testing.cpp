#include "services/camera/scene/scene_testing.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace xhmap::scene::testing {

SceneOptions DemoCameraScene(double pitch_rad, double roll_rad) {
  SceneOptions o;
  o.camera = geometry::StereoCamera{{486.0, 0.12, 319.5, 239.5}, 640, 480};
  o.mounting.height_m = 0.6;
  o.mounting.pitch_rad = pitch_rad;
  o.mounting.roll_rad = roll_rad;
  o.max_range_m = 20.0;
  return o;
}

Box MakeBox(double x, double y, double sx, double sy, double sz, double yaw_rad) {
  Box b;
  b.center_m = {x, y};
  b.size_m = {sx, sy, sz};
  b.yaw_rad = yaw_rad;
  return b;
}

Cylinder MakeCylinder(double x, double y, double r, double h) {
  Cylinder c;
  c.center_m = {x, y};
  c.radius_m = r;
  c.height_m = h;
  return c;
}

double DistanceToFootprint(const GroundTruthObstacle& o, double x, double y) {
  const double dx = std::max(0.0, std::abs(x - o.center_m.x()) - 0.5 * o.footprint_m.x());
  const double dy = std::max(0.0, std::abs(y - o.center_m.y()) - 0.5 * o.footprint_m.y());
  return std::hypot(dx, dy);
}

bool IsGroundSteeperThan(const GroundOptions& g, double x, double /*y*/, double slope_limit_rad,
                         double within_m) {
  const double lo = x - within_m;
  const double hi = std::min(x + within_m, g.end_x_m);
  if (lo > g.end_x_m) return false;
  if (g.end_x_m <= x + within_m) return true;  // the drop-off is a step down
  for (std::size_t i = 0; i < g.segments.size(); ++i) {
    const FloorSegment& s = g.segments[i];
    if (s.start_x_m > hi) break;
    const double next = i + 1 < g.segments.size() ? g.segments[i + 1].start_x_m
                                                  : std::numeric_limits<double>::infinity();
    if (s.step_m != 0.0 && s.start_x_m >= lo) return true;
    // The segment covers [start_x_m, next).
    if (std::abs(s.slope_rad) > slope_limit_rad && next > lo) return true;
  }
  return false;
}

double Fb(const SceneOptions& o) { return o.camera.focal_px * o.camera.baseline_m; }

std::uint16_t LabelAt(const Frame& f, int u, int v) { return f.label.at<std::uint16_t>(v, u); }
float DispAt(const Frame& f, int u, int v) { return f.disparity.at<float>(v, u); }

double Bilinear(const cv::Mat& m, double u, double v) {
  const int u0 = static_cast<int>(std::floor(u));
  const int v0 = static_cast<int>(std::floor(v));
  const double a = u - u0;
  const double b = v - v0;
  const auto at = [&](int uu, int vv) {
    return m.type() == CV_32FC1 ? double(m.at<float>(vv, uu)) : double(m.at<std::uint8_t>(vv, uu));
  };
  return (1 - b) * ((1 - a) * at(u0, v0) + a * at(u0 + 1, v0)) +
         b * ((1 - a) * at(u0, v0 + 1) + a * at(u0 + 1, v0 + 1));
}

}  // namespace xhmap::scene::testing
