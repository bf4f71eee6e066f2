#include "services/camera/scene/scene_testing.h"

#include <cmath>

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
