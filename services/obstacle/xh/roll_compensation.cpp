#include "services/obstacle/xh/roll_compensation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace xhmap::xh {
namespace {

template <typename T>
void Rotate(const cv::Mat& src, const ImageRotation& r, cv::Mat& dst) {
  for (int v = 0; v < dst.rows; ++v) {
    T* out = dst.ptr<T>(v);
    for (int u = 0; u < dst.cols; ++u) {
      double us = 0.0;
      double vs = 0.0;
      r.Inverse(u, v, us, vs);
      const long ui = std::lround(us);
      const long vi = std::lround(vs);
      out[u] = (ui >= 0 && ui < src.cols && vi >= 0 && vi < src.rows)
                   ? src.ptr<T>(static_cast<int>(vi))[ui]
                   : T(0);
    }
  }
}

}  // namespace

ImageRotation RollCompensation(double measured_roll_rad, double calibrated_roll_rad, double cx_px,
                               double cy_px) {
  ImageRotation r;
  r.angle_rad = measured_roll_rad - calibrated_roll_rad;
  r.cos_a = std::cos(r.angle_rad);
  r.sin_a = std::sin(r.angle_rad);
  r.cx_px = cx_px;
  r.cy_px = cy_px;
  return r;
}

bool IsIdentity(const ImageRotation& r, int width, int height) {
  // A rotation by a moves a point at distance rho from the centre by
  // 2 rho |sin(a / 2)|; the farthest pixel is a corner.
  const double dx = std::max(std::abs(r.cx_px), std::abs(width - 1 - r.cx_px));
  const double dy = std::max(std::abs(r.cy_px), std::abs(height - 1 - r.cy_px));
  const double shift = 2.0 * std::hypot(dx, dy) * std::abs(std::sin(0.5 * r.angle_rad));
  return shift < 0.5 - 1e-9;
}

void CompensateRoll(const cv::Mat& src, const ImageRotation& rotation, cv::Mat& dst) {
  if (src.type() != CV_32FC1 && src.type() != CV_8UC1) {
    throw std::invalid_argument("CompensateRoll: disparity must be CV_32FC1 or CV_8UC1");
  }
  if (src.data == dst.data) throw std::invalid_argument("CompensateRoll: src and dst alias");
  dst.create(src.size(), src.type());
  if (src.type() == CV_32FC1) {
    Rotate<float>(src, rotation, dst);
  } else {
    Rotate<std::uint8_t>(src, rotation, dst);
  }
}

}  // namespace xhmap::xh
