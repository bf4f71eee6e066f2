#include "services/camera/scene/texture.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <opencv2/core/utility.hpp>

namespace xhmap::scene {
namespace {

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

// Grey level of the surface hit by the ray with parameter t.
std::uint8_t ShadePixel(const View& view, const Floor& floor, const std::vector<Body>& bodies,
                        int u, int v, float t, std::uint16_t label, double focal_px) {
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
    bool on_step_face = false;
    if (!floor.flat()) normal = floor.NormalAt(p, &on_step_face);
    if (on_step_face) {
      // A vertical face: textured over (y, z), darker than the floor.
      sx = p.y();
      sy = p.z();
      seed = 23;
      base = 100.0;
    }
  } else {
    const std::size_t i = label - kLabelObstacleBase;
    const Body& b = bodies[i];
    const Eigen::Vector2d l = b.ToLocal(p.x(), p.y());
    int face = 0;
    if (b.kind == Body::Kind::kBox) {
      const double gap_x = b.half_x - std::abs(l.x());
      const double gap_y = b.half_y - std::abs(l.y());
      const double gap_z = b.top() - p.z();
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
      if (b.top() - p.z() < b.half_x - radial) {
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

}  // namespace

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

void Shade(const View& view, const Floor& floor, const std::vector<Body>& bodies,
           const cv::Mat& depth, const cv::Mat& label, double focal_px, cv::Mat& image) {
  image.create(depth.size(), CV_8UC1);
  cv::parallel_for_(cv::Range(0, depth.rows), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const float* d_row = depth.ptr<float>(v);
      const std::uint16_t* l_row = label.ptr<std::uint16_t>(v);
      std::uint8_t* out = image.ptr<std::uint8_t>(v);
      for (int u = 0; u < depth.cols; ++u) {
        out[u] = ShadePixel(view, floor, bodies, u, v, d_row[u], l_row[u], focal_px);
      }
    }
  });
}

}  // namespace xhmap::scene
