#include "services/camera/scene/ray_cast.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace xhmap::scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Obstacle corners closer than this to the camera plane [m] make the
// obstacle's screen rectangle unbounded (it is then tested on every pixel).
constexpr double kMinCornerDepthM = 1e-3;
constexpr double kParallelEps = 1e-12;

// Entry parameter of the ray into an oriented box, or kInf. A camera inside
// the box sees nothing of it.
double IntersectBox(const Body& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector2d ol = b.ToLocal(o.x(), o.y());
  const double dlx = b.cos_yaw * d.x() + b.sin_yaw * d.y();
  const double dly = -b.sin_yaw * d.x() + b.cos_yaw * d.y();
  double t_near = -kInf;
  double t_far = kInf;
  const auto slab = [&](double origin, double dir, double lo, double hi) {
    if (std::abs(dir) < kParallelEps) {
      if (origin < lo || origin > hi) t_far = -kInf;
      return;
    }
    const double inv = 1.0 / dir;
    double t0 = (lo - origin) * inv;
    double t1 = (hi - origin) * inv;
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  };
  slab(ol.x(), dlx, -b.half_x, b.half_x);
  slab(ol.y(), dly, -b.half_y, b.half_y);
  slab(o.z(), d.z(), b.base, b.top());
  if (t_near > t_far || t_near <= 0.0) return kInf;
  return t_near;
}

// Entry parameter of the ray into a vertical cylinder (side or top cap), or
// kInf.
double IntersectCylinder(const Body& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double qx = o.x() - b.center.x();
  const double qy = o.y() - b.center.y();
  const double r2 = b.half_x * b.half_x;
  double best = kInf;
  const double a = d.x() * d.x() + d.y() * d.y();
  const double q2 = qx * qx + qy * qy;
  if (a > kParallelEps && q2 > r2) {
    const double half_b = qx * d.x() + qy * d.y();
    const double disc = half_b * half_b - a * (q2 - r2);
    if (disc >= 0.0) {
      const double t = (-half_b - std::sqrt(disc)) / a;
      const double z = o.z() + t * d.z();
      if (t > 0.0 && z >= b.base && z <= b.top()) best = t;
    }
  }
  if (o.z() > b.top() && d.z() < 0.0) {
    const double t = (b.top() - o.z()) / d.z();
    const double x = qx + t * d.x();
    const double y = qy + t * d.y();
    if (t > 0.0 && t < best && x * x + y * y <= r2) best = t;
  }
  return best;
}

// The floor z = 0: a ray hits it when it points down.
void CastFlatFloor(const View& view, const geometry::StereoCamera& c, cv::Mat& depth,
                   cv::Mat& label) {
  const float inf = std::numeric_limits<float>::infinity();
  const double oz = view.origin.z();
  for (int v = 0; v < c.height; ++v) {
    float* d_row = depth.ptr<float>(v);
    std::uint16_t* l_row = label.ptr<std::uint16_t>(v);
    const double dz0 = view.d0.z() + v * view.dv.z();
    const double dzu = view.du.z();
    for (int u = 0; u < c.width; ++u) {
      const double dz = dz0 + u * dzu;
      const bool hit = dz < 0.0;
      d_row[u] = hit ? static_cast<float>(-oz / dz) : inf;
      l_row[u] = hit ? kLabelFloor : kLabelNone;
    }
  }
}

// The shaped floor, row by row.
void CastFloor(const View& view, const Floor& floor, const geometry::StereoCamera& c,
               cv::Mat& depth, cv::Mat& label) {
  for (int v = 0; v < c.height; ++v) {
    float* d_row = depth.ptr<float>(v);
    std::uint16_t* l_row = label.ptr<std::uint16_t>(v);
    floor.IntersectRow(view.origin, view.Direction(0, v), view.du, c.width, d_row);
    for (int u = 0; u < c.width; ++u) {
      l_row[u] = d_row[u] < std::numeric_limits<float>::infinity() ? kLabelFloor : kLabelNone;
    }
  }
}

}  // namespace

View MakeView(const geometry::StereoCamera& c, const Eigen::Matrix3d& optical_to_base,
              const Eigen::Vector3d& origin) {
  View w;
  w.origin = origin;
  w.du = optical_to_base.col(0) / c.focal_px;
  w.dv = optical_to_base.col(1) / c.focal_px;
  w.d0 = optical_to_base.col(2) - c.cx_px * w.du - c.cy_px * w.dv;
  w.base_to_optical = optical_to_base.transpose();
  return w;
}

std::vector<Body> BodiesAt(const SceneOptions& o, double time_s) {
  std::vector<Body> bodies;
  bodies.reserve(o.boxes.size() + o.cylinders.size());
  for (const Box& b : o.boxes) {
    Body body;
    body.kind = Body::Kind::kBox;
    body.center = b.center_m + b.velocity_mps * time_s;
    body.cos_yaw = std::cos(b.yaw_rad);
    body.sin_yaw = std::sin(b.yaw_rad);
    body.half_x = 0.5 * b.size_m.x();
    body.half_y = 0.5 * b.size_m.y();
    body.base = BaseHeightAt(o.ground, body.center.x(), body.center.y());
    body.height = b.size_m.z();
    bodies.push_back(body);
  }
  for (const Cylinder& c : o.cylinders) {
    Body body;
    body.kind = Body::Kind::kCylinder;
    body.center = c.center_m + c.velocity_mps * time_s;
    body.half_x = c.radius_m;
    body.half_y = c.radius_m;
    body.base = BaseHeightAt(o.ground, body.center.x(), body.center.y());
    body.height = c.height_m;
    bodies.push_back(body);
  }
  return bodies;
}

double Intersect(const Body& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  return b.kind == Body::Kind::kBox ? IntersectBox(b, o, d) : IntersectCylinder(b, o, d);
}

PixelRect ScreenRect(const Body& b, const View& view, const geometry::StereoCamera& c) {
  const PixelRect full{0, 0, c.width - 1, c.height - 1};
  double u_min = kInf, u_max = -kInf, v_min = kInf, v_max = -kInf;
  bool all_behind = true;
  bool any_near = false;
  for (int i = 0; i < 8; ++i) {
    const double lx = (i & 1) ? b.half_x : -b.half_x;
    const double ly = (i & 2) ? b.half_y : -b.half_y;
    const double z = (i & 4) ? b.top() : b.base;
    const Eigen::Vector3d corner(b.center.x() + b.cos_yaw * lx - b.sin_yaw * ly,
                                 b.center.y() + b.sin_yaw * lx + b.cos_yaw * ly, z);
    const Eigen::Vector3d p = view.base_to_optical * (corner - view.origin);
    all_behind = all_behind && p.z() <= 0.0;
    if (p.z() < kMinCornerDepthM) {
      any_near = true;
      continue;
    }
    const double u = c.cx_px + c.focal_px * p.x() / p.z();
    const double v = c.cy_px + c.focal_px * p.y() / p.z();
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  }
  // A convex body wholly behind the camera is invisible.
  if (all_behind) return PixelRect{};
  if (any_near) return full;
  const auto clamp_to = [](double x, int hi) {
    return static_cast<int>(std::clamp(x, -1.0, static_cast<double>(hi) + 1.0));
  };
  PixelRect r;
  r.left = std::max(0, clamp_to(std::floor(u_min), c.width));
  r.right = std::min(c.width - 1, clamp_to(std::ceil(u_max), c.width));
  r.top = std::max(0, clamp_to(std::floor(v_min), c.height));
  r.bottom = std::min(c.height - 1, clamp_to(std::ceil(v_max), c.height));
  return r;
}

void Cast(const View& view, const Floor& floor, const std::vector<Body>& bodies,
          const geometry::StereoCamera& c, cv::Mat& depth, cv::Mat& label) {
  depth.create(c.height, c.width, CV_32FC1);
  label.create(c.height, c.width, CV_16UC1);
  if (floor.flat()) {
    CastFlatFloor(view, c, depth, label);
  } else {
    CastFloor(view, floor, c, depth, label);
  }
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Body& b = bodies[i];
    const PixelRect r = ScreenRect(b, view, c);
    const auto id = static_cast<std::uint16_t>(kLabelObstacleBase + i);
    for (int v = r.top; v <= r.bottom; ++v) {
      float* d_row = depth.ptr<float>(v);
      std::uint16_t* l_row = label.ptr<std::uint16_t>(v);
      for (int u = r.left; u <= r.right; ++u) {
        const double t = Intersect(b, view.origin, view.Direction(u, v));
        if (t < d_row[u]) {
          d_row[u] = static_cast<float>(t);
          l_row[u] = id;
        }
      }
    }
  }
}

}  // namespace xhmap::scene
