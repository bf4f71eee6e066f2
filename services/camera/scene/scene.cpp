#include "services/camera/scene/scene.h"
#include "services/common/geometry/angles.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core/utility.hpp>

namespace xhmap::scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Obstacle corners closer than this to the camera plane [m] make the
// obstacle's screen rectangle unbounded (it is then tested on every pixel).
constexpr double kMinCornerDepthM = 1e-3;
constexpr double kParallelEps = 1e-12;
using geometry::kPi;

// Number of entries of the normal deviate table (indexed by 16 random bits).
constexpr int kNormalTableSize = 1 << 16;

// Stream ids mixed into the frame seed so each kind of noise has its own
// generator.
constexpr std::uint64_t kDisparityStream = 0x1d15a;
constexpr std::uint64_t kLeftImageStream = 0x1ef7;
constexpr std::uint64_t kRightImageStream = 0x5197;

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t FrameSeed(std::uint64_t seed, double time_s, std::uint64_t stream) {
  std::uint64_t time_bits = 0;
  static_assert(sizeof(time_bits) == sizeof(time_s), "double must be 64 bits");
  std::memcpy(&time_bits, &time_s, sizeof(time_bits));
  return SplitMix64(SplitMix64(SplitMix64(seed) ^ time_bits) ^ stream);
}

// Standard normal cumulative distribution.
double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Standard normal quantile: a rational first guess (Acklam) polished by
// Newton steps on NormalCdf.
double NormalQuantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x = 0.0;
  if (p < kLow || p > 1.0 - kLow) {
    const double q = std::sqrt(-2.0 * std::log(p < kLow ? p : 1.0 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    if (p > 1.0 - kLow) x = -x;
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  const double inv_sqrt_2pi = 1.0 / std::sqrt(2.0 * kPi);
  for (int i = 0; i < 3; ++i) {
    x -= (NormalCdf(x) - p) / (inv_sqrt_2pi * std::exp(-0.5 * x * x));
  }
  return x;
}

// Standard normal quantiles at (i + 0.5) / 65536. Sixteen random bits pick a
// deviate; tails are cut at about 4.3 sigma. Much cheaper than
// std::normal_distribution, and the same sequence on every platform.
const std::vector<float>& NormalTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(kNormalTableSize);
    for (int i = 0; i < kNormalTableSize / 2; ++i) {
      const double x = NormalQuantile((i + 0.5) / kNormalTableSize);
      t[i] = static_cast<float>(x);
      t[kNormalTableSize - 1 - i] = static_cast<float>(-x);
    }
    return t;
  }();
  return table;
}

// The rays of one camera: the ray through pixel (u, v) is
// origin + t * (d0 + u * du + v * dv), and t is the depth along the optical
// axis because the optical-frame direction is ((u - cx) / f, (v - cy) / f, 1).
struct View {
  Eigen::Vector3d origin;
  Eigen::Vector3d d0;
  Eigen::Vector3d du;
  Eigen::Vector3d dv;
  Eigen::Matrix3d base_to_optical;

  Eigen::Vector3d Direction(int u, int v) const { return d0 + double(u) * du + double(v) * dv; }
};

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

// An obstacle at the frame time.
struct Body {
  enum class Kind { kBox, kCylinder };
  Kind kind = Kind::kBox;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // [m]
  double cos_yaw = 1.0;
  double sin_yaw = 0.0;
  double half_x = 0.0;  // [m] box half extents, or the cylinder radius
  double half_y = 0.0;
  double height = 0.0;  // [m]

  // Base_link xy offset from the centre, expressed in the body's frame.
  Eigen::Vector2d ToLocal(double x, double y) const {
    const double dx = x - center.x();
    const double dy = y - center.y();
    return {cos_yaw * dx + sin_yaw * dy, -sin_yaw * dx + cos_yaw * dy};
  }
};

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
    body.height = b.size_m.z();
    bodies.push_back(body);
  }
  for (const Cylinder& c : o.cylinders) {
    Body body;
    body.kind = Body::Kind::kCylinder;
    body.center = c.center_m + c.velocity_mps * time_s;
    body.half_x = c.radius_m;
    body.half_y = c.radius_m;
    body.height = c.height_m;
    bodies.push_back(body);
  }
  return bodies;
}

// Entry parameter of the ray into an oriented box standing on the floor, or
// kInf. A camera inside the box sees nothing of it.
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
  slab(o.z(), d.z(), 0.0, b.height);
  if (t_near > t_far || t_near <= 0.0) return kInf;
  return t_near;
}

// Entry parameter of the ray into a vertical cylinder standing on the floor
// (side or top cap), or kInf.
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
      if (t > 0.0 && z >= 0.0 && z <= b.height) best = t;
    }
  }
  if (o.z() > b.height && d.z() < 0.0) {
    const double t = (b.height - o.z()) / d.z();
    const double x = qx + t * d.x();
    const double y = qy + t * d.y();
    if (t > 0.0 && t < best && x * x + y * y <= r2) best = t;
  }
  return best;
}

double Intersect(const Body& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  return b.kind == Body::Kind::kBox ? IntersectBox(b, o, d) : IntersectCylinder(b, o, d);
}

// Pixel rectangle (inclusive) that contains the projection of a body, from
// the eight corners of its bounding prism; the whole image when a corner is
// near or behind the camera plane, nothing when all are behind it. Empty when
// left > right or top > bottom.
struct PixelRect {
  int left = 0;
  int top = 0;
  int right = -1;
  int bottom = -1;
};

PixelRect ScreenRect(const Body& b, const View& view, const geometry::StereoCamera& c) {
  const PixelRect full{0, 0, c.width - 1, c.height - 1};
  double u_min = kInf, u_max = -kInf, v_min = kInf, v_max = -kInf;
  bool all_behind = true;
  bool any_near = false;
  for (int i = 0; i < 8; ++i) {
    const double lx = (i & 1) ? b.half_x : -b.half_x;
    const double ly = (i & 2) ? b.half_y : -b.half_y;
    const double z = (i & 4) ? b.height : 0.0;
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

// Ray casts one camera: 'depth' (CV_32FC1, ray parameter = optical depth [m],
// +inf where nothing is hit) and 'label' (CV_16UC1) of the nearest surface at
// any distance.
void Cast(const View& view, const std::vector<Body>& bodies, const geometry::StereoCamera& c,
          cv::Mat& depth, cv::Mat& label) {
  depth.create(c.height, c.width, CV_32FC1);
  label.create(c.height, c.width, CV_16UC1);
  const float inf = std::numeric_limits<float>::infinity();
  const double oz = view.origin.z();
  for (int v = 0; v < c.height; ++v) {
    float* d_row = depth.ptr<float>(v);
    std::uint16_t* l_row = label.ptr<std::uint16_t>(v);
    const double dz0 = view.d0.z() + v * view.dv.z();
    const double dzu = view.du.z();
    for (int u = 0; u < c.width; ++u) {
      const double dz = dz0 + u * dzu;
      const bool floor = dz < 0.0;
      d_row[u] = floor ? static_cast<float>(-oz / dz) : inf;
      l_row[u] = floor ? kLabelFloor : kLabelNone;
    }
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

// --- Procedural texture -----------------------------------------------------

std::uint32_t Hash(std::int32_t x, std::int32_t y, std::uint32_t seed) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^
                    static_cast<std::uint32_t>(y) * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return h;
}

double Lattice(std::int32_t x, std::int32_t y, std::uint32_t seed) {
  return (Hash(x, y, seed) >> 8) * (1.0 / 16777216.0);
}

// Smoothly interpolated lattice noise in [0, 1) with unit cells.
double ValueNoise(double x, double y, std::uint32_t seed) {
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  const auto ix = static_cast<std::int32_t>(fx);
  const auto iy = static_cast<std::int32_t>(fy);
  double tx = x - fx;
  double ty = y - fy;
  tx = tx * tx * (3.0 - 2.0 * tx);
  ty = ty * ty * (3.0 - 2.0 * ty);
  const double a = Lattice(ix, iy, seed);
  const double b = Lattice(ix + 1, iy, seed);
  const double c = Lattice(ix, iy + 1, seed);
  const double d = Lattice(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// Multi-scale texture of a surface point given in surface coordinates
// (sx, sy) [m]. Octaves finer than about two pixel footprints fade out so
// that both views sample the same band-limited pattern; the result is
// contrast-stretched to roughly [0, 1].
double Texture(double sx, double sy, std::uint32_t seed, double footprint_m) {
  constexpr int kOctaves = 5;
  constexpr double kFinestCellM = 0.008;
  double sum = 0.0;
  double weight = 0.0;
  double cell = kFinestCellM * double(1 << (kOctaves - 1));
  for (int k = kOctaves - 1; k >= 0; --k, cell *= 0.5) {
    const double ratio = cell / footprint_m;  // cell size in pixels
    const double w = k == kOctaves - 1 ? 1.0 : std::clamp((ratio - 1.5) / 1.5, 0.0, 1.0);
    if (w <= 0.0) break;
    sum += w * ValueNoise(sx / cell, sy / cell, seed + 0x9e37u * std::uint32_t(k));
    weight += w;
  }
  const double n = sum / weight;
  constexpr double kGain = 3.0;
  return std::clamp(0.5 + kGain * (n - 0.5), 0.0, 1.0);
}

// Grey level of the surface hit by the ray with parameter t.
std::uint8_t ShadePixel(const View& view, const std::vector<Body>& bodies, int u, int v, float t,
                        std::uint16_t label, double focal_px) {
  constexpr double kSkyGrey = 215.0;
  constexpr double kMinCosIncidence = 0.02;
  if (label == kLabelNone) return static_cast<std::uint8_t>(kSkyGrey);
  const Eigen::Vector3d d = view.Direction(u, v);
  const Eigen::Vector3d p = view.origin + static_cast<double>(t) * d;
  const double pixel_m = static_cast<double>(t) * d.norm() / focal_px;
  const auto footprint = [&](const Eigen::Vector3d& normal) {
    const double cos_inc = std::max(std::abs(normal.dot(d)) / d.norm(), kMinCosIncidence);
    return pixel_m / std::sqrt(cos_inc);
  };
  double sx = 0.0, sy = 0.0, base = 128.0, amplitude = 200.0;
  std::uint32_t seed = 17;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  if (label == kLabelFloor) {
    sx = p.x();
    sy = p.y();
  } else {
    const std::size_t i = label - kLabelObstacleBase;
    const Body& b = bodies[i];
    const Eigen::Vector2d l = b.ToLocal(p.x(), p.y());
    int face = 0;
    if (b.kind == Body::Kind::kBox) {
      const double gap_x = b.half_x - std::abs(l.x());
      const double gap_y = b.half_y - std::abs(l.y());
      const double gap_z = b.height - p.z();
      if (gap_z <= gap_x && gap_z <= gap_y) {
        face = 0;
        sx = l.x();
        sy = l.y();
      } else if (gap_x <= gap_y) {
        face = l.x() > 0 ? 1 : 2;
        sx = l.y();
        sy = p.z();
        normal = Eigen::Vector3d(b.cos_yaw, b.sin_yaw, 0.0);
      } else {
        face = l.y() > 0 ? 3 : 4;
        sx = l.x();
        sy = p.z();
        normal = Eigen::Vector3d(-b.sin_yaw, b.cos_yaw, 0.0);
      }
    } else {
      const double radial = l.norm();
      if (b.height - p.z() < b.half_x - radial) {
        face = 0;
        sx = l.x();
        sy = l.y();
      } else {
        face = 1;
        sx = std::atan2(l.y(), l.x()) * b.half_x;
        sy = p.z();
        normal = Eigen::Vector3d(p.x() - b.center.x(), p.y() - b.center.y(), 0.0).normalized();
      }
    }
    seed = 101u + 16u * static_cast<std::uint32_t>(i) + static_cast<std::uint32_t>(face);
    // Faces differ in brightness so obstacle outlines show in the images.
    base = 70.0 + 25.0 * ((i + face) % 5);
    amplitude = 130.0;
  }
  const double n = Texture(sx, sy, seed, footprint(normal));
  const double grey = base + amplitude * (n - 0.5);
  return static_cast<std::uint8_t>(std::clamp(std::lround(grey), 0L, 255L));
}

// Pixels are independent, so rows are shaded in parallel; the result does
// not depend on the number of threads.
void Shade(const View& view, const std::vector<Body>& bodies, const cv::Mat& depth,
           const cv::Mat& label, double focal_px, cv::Mat& image) {
  image.create(depth.size(), CV_8UC1);
  cv::parallel_for_(cv::Range(0, depth.rows), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const float* d_row = depth.ptr<float>(v);
      const std::uint16_t* l_row = label.ptr<std::uint16_t>(v);
      std::uint8_t* out = image.ptr<std::uint8_t>(v);
      for (int u = 0; u < depth.cols; ++u) {
        out[u] = ShadePixel(view, bodies, u, v, d_row[u], l_row[u], focal_px);
      }
    }
  });
}

// Adds Gaussian noise of 'sigma' grey levels; one 64-bit draw gives four
// deviates.
void AddImageNoise(double sigma, std::uint64_t seed, cv::Mat& image) {
  if (sigma <= 0.0) return;
  const std::vector<float>& normal = NormalTable();
  const auto s = static_cast<float>(sigma);
  std::mt19937_64 rng(seed);
  std::uint64_t bits = 0;
  int left_in_bits = 0;
  for (int v = 0; v < image.rows; ++v) {
    std::uint8_t* row = image.ptr<std::uint8_t>(v);
    for (int u = 0; u < image.cols; ++u) {
      if (left_in_bits == 0) {
        bits = rng();
        left_in_bits = 4;
      }
      const float n = normal[bits & 0xffffu];
      bits >>= 16;
      --left_in_bits;
      const long g = std::lround(row[u] + s * n);
      row[u] = static_cast<std::uint8_t>(std::clamp(g, 0L, 255L));
    }
  }
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("scene options: " + what);
}

}  // namespace

void ValidateSceneOptions(const SceneOptions& o) {
  const auto finite = [](double x) { return std::isfinite(x); };
  const geometry::StereoCamera& c = o.camera;
  Require(finite(c.focal_px) && c.focal_px > 0.0, "camera.focal_px must be positive");
  Require(finite(c.baseline_m) && c.baseline_m > 0.0, "camera.baseline_m must be positive");
  Require(finite(c.cx_px) && finite(c.cy_px), "camera.cx_px and cy_px must be finite");
  Require(c.width > 0 && c.height > 0, "camera.width and height must be positive");
  const geometry::CameraMounting& m = o.mounting;
  Require(finite(m.height_m) && m.height_m > 0.0, "mounting.height_m must be positive");
  Require(finite(m.pitch_rad) && std::abs(m.pitch_rad) < 0.5 * kPi,
          "mounting.pitch_rad must be within (-pi/2, pi/2)");
  Require(finite(m.roll_rad) && std::abs(m.roll_rad) <= kPi,
          "mounting.roll_rad must be within [-pi, pi]");
  Require(RightCameraCentre(c, m).z() > 0.0, "the right camera must be above the floor");
  Require(finite(o.max_range_m) && o.max_range_m > 0.0, "max_range_m must be positive");
  const NoiseOptions& n = o.noise;
  Require(finite(n.disparity_sigma_px) && n.disparity_sigma_px >= 0.0,
          "noise.disparity_sigma_px must be >= 0");
  Require(finite(n.dropout_fraction) && n.dropout_fraction >= 0.0 && n.dropout_fraction <= 1.0,
          "noise.dropout_fraction must be within [0, 1]");
  Require(finite(n.image_sigma) && n.image_sigma >= 0.0, "noise.image_sigma must be >= 0");
  for (std::size_t i = 0; i < o.boxes.size(); ++i) {
    const Box& b = o.boxes[i];
    const std::string at = "boxes[" + std::to_string(i) + "]";
    Require(b.center_m.allFinite() && b.velocity_mps.allFinite() && finite(b.yaw_rad),
            at + ": center_m, velocity_mps and yaw_rad must be finite");
    Require(b.size_m.allFinite() && (b.size_m.array() > 0.0).all(),
            at + ".size_m must be positive");
  }
  for (std::size_t i = 0; i < o.cylinders.size(); ++i) {
    const Cylinder& c2 = o.cylinders[i];
    const std::string at = "cylinders[" + std::to_string(i) + "]";
    Require(c2.center_m.allFinite() && c2.velocity_mps.allFinite(),
            at + ": center_m and velocity_mps must be finite");
    Require(finite(c2.radius_m) && c2.radius_m > 0.0, at + ".radius_m must be positive");
    Require(finite(c2.height_m) && c2.height_m > 0.0, at + ".height_m must be positive");
  }
  const std::size_t obstacles = o.boxes.size() + o.cylinders.size();
  Require(obstacles <= std::size_t(std::numeric_limits<std::uint16_t>::max() - kLabelObstacleBase),
          "too many obstacles for 16-bit labels");
}

Eigen::Matrix3d OpticalToBaseRotation(const geometry::CameraMounting& m) {
  Eigen::Matrix3d r0;
  // Columns: optical x, y, z expressed in base_link for an unrotated camera.
  r0 << 0.0, 0.0, 1.0,  //
      -1.0, 0.0, 0.0,   //
      0.0, -1.0, 0.0;
  const Eigen::Matrix3d pitch =
      Eigen::AngleAxisd(m.pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d roll =
      Eigen::AngleAxisd(m.roll_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return pitch * roll * r0;
}

Eigen::Vector3d LeftCameraCentre(const geometry::CameraMounting& m) {
  return Eigen::Vector3d(0.0, 0.0, m.height_m);
}

Eigen::Vector3d RightCameraCentre(const geometry::StereoCamera& c,
                                  const geometry::CameraMounting& m) {
  return LeftCameraCentre(m) + c.baseline_m * OpticalToBaseRotation(m).col(0);
}

std::vector<GroundTruthObstacle> GroundTruthAt(const SceneOptions& o, double time_s) {
  std::vector<GroundTruthObstacle> out;
  out.reserve(o.boxes.size() + o.cylinders.size());
  int index = 0;
  for (const Box& b : o.boxes) {
    GroundTruthObstacle g;
    g.index = index++;
    g.center_m = b.center_m + b.velocity_mps * time_s;
    const double c = std::abs(std::cos(b.yaw_rad));
    const double s = std::abs(std::sin(b.yaw_rad));
    g.footprint_m =
        Eigen::Vector2d(c * b.size_m.x() + s * b.size_m.y(), s * b.size_m.x() + c * b.size_m.y());
    g.height_m = b.size_m.z();
    g.velocity_mps = b.velocity_mps;
    out.push_back(g);
  }
  for (const Cylinder& cy : o.cylinders) {
    GroundTruthObstacle g;
    g.index = index++;
    g.center_m = cy.center_m + cy.velocity_mps * time_s;
    g.footprint_m = Eigen::Vector2d::Constant(2.0 * cy.radius_m);
    g.height_m = cy.height_m;
    g.velocity_mps = cy.velocity_mps;
    out.push_back(g);
  }
  return out;
}

Scene::Scene(SceneOptions options) : options_(std::move(options)) {
  ValidateSceneOptions(options_);
  optical_to_base_ = OpticalToBaseRotation(options_.mounting);
  left_centre_ = LeftCameraCentre(options_.mounting);
  right_centre_ = RightCameraCentre(options_.camera, options_.mounting);
}

int Scene::obstacle_count() const {
  return static_cast<int>(options_.boxes.size() + options_.cylinders.size());
}

Frame Scene::Render(double time_s, bool with_images) const {
  Frame frame;
  RenderInto(time_s, with_images, frame);
  return frame;
}

void Scene::RenderInto(double time_s, bool with_images, Frame& frame) const {
  const geometry::StereoCamera& c = options_.camera;
  const std::vector<Body> bodies = BodiesAt(options_, time_s);
  const View left = MakeView(c, optical_to_base_, left_centre_);

  frame.time_s = time_s;
  frame.obstacles = GroundTruthAt(options_, time_s);

  cv::Mat depth;
  Cast(left, bodies, c, depth, frame.label);

  if (with_images) {
    Shade(left, bodies, depth, frame.label, c.focal_px, frame.left);
    const View right = MakeView(c, optical_to_base_, right_centre_);
    cv::Mat right_depth, right_label;
    Cast(right, bodies, c, right_depth, right_label);
    Shade(right, bodies, right_depth, right_label, c.focal_px, frame.right);
    AddImageNoise(options_.noise.image_sigma,
                  FrameSeed(options_.noise.seed, time_s, kLeftImageStream), frame.left);
    AddImageNoise(options_.noise.image_sigma,
                  FrameSeed(options_.noise.seed, time_s, kRightImageStream), frame.right);
  } else {
    frame.left.release();
    frame.right.release();
  }

  // Depth to disparity; too deep surfaces become no match.
  frame.disparity.create(c.height, c.width, CV_32FC1);
  const double fb = c.focal_px * c.baseline_m;
  const float max_depth = static_cast<float>(options_.max_range_m);
  for (int v = 0; v < c.height; ++v) {
    const float* d_row = depth.ptr<float>(v);
    std::uint16_t* l_row = frame.label.ptr<std::uint16_t>(v);
    float* out = frame.disparity.ptr<float>(v);
    for (int u = 0; u < c.width; ++u) {
      if (d_row[u] <= max_depth) {
        out[u] = static_cast<float>(fb / d_row[u]);
      } else {
        out[u] = 0.0f;
        l_row[u] = kLabelNone;
      }
    }
  }

  const NoiseOptions& noise = options_.noise;
  if (noise.disparity_sigma_px > 0.0 || noise.dropout_fraction > 0.0) {
    std::mt19937_64 rng(FrameSeed(noise.seed, time_s, kDisparityStream));
    const std::vector<float>& normal = NormalTable();
    const auto sigma = static_cast<float>(noise.disparity_sigma_px);
    // One draw per valid pixel: the top 32 bits decide the dropout, the low
    // 16 bits pick the Gaussian deviate.
    const double dropout_threshold = noise.dropout_fraction * 4294967296.0;  // 2^32
    for (int v = 0; v < c.height; ++v) {
      float* row = frame.disparity.ptr<float>(v);
      for (int u = 0; u < c.width; ++u) {
        if (row[u] <= 0.0f) continue;
        const std::uint64_t bits = rng();
        if (static_cast<double>(bits >> 32) < dropout_threshold) {
          row[u] = 0.0f;
          continue;
        }
        const float d = row[u] + sigma * normal[bits & 0xffffu];
        row[u] = d > 0.0f ? d : 0.0f;
      }
    }
  }
}

}  // namespace xhmap::scene
