#include "services/obstacle/xh/height_band.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace xhmap::xh {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

template <typename T>
void ApplyRows(const cv::Mat& src, int first_row, const MetricBand& band, cv::Mat& dst,
               cv::Mat* removed) {
  for (int v = 0; v < src.rows; ++v) {
    const T* in = src.ptr<T>(v);
    T* out = dst.ptr<T>(v);
    std::uint8_t* mask = removed ? removed->ptr<std::uint8_t>(v) : nullptr;
    const DisparityInterval keep = MetricBandInterval(band, v);
    for (int u = 0; u < src.cols; ++u) {
      const float d = static_cast<float>(in[u]);
      const bool valid = d > 0.0f && d <= std::numeric_limits<float>::max();
      const bool drop_band = valid && !keep.Contains(d);
      out[u] = (v < first_row || drop_band) ? T(0) : in[u];
      if (mask) mask[u] = (v >= first_row && drop_band) ? 255 : 0;
    }
  }
}

}  // namespace

void ValidateHeightBandOptions(const HeightBandOptions& o) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("height band: " + what);
  };
  require(std::isfinite(o.top_fraction) && o.top_fraction >= 0.0 && o.top_fraction < 1.0,
          "top_fraction must be in [0, 1)");
  require(std::isfinite(o.min_height_m) && std::isfinite(o.max_height_m), "heights must be finite");
  require(!o.metric_enabled || o.min_height_m < o.max_height_m,
          "min_height_m must be below max_height_m");
}

int FirstUsedRow(double top_fraction, int rows) {
  return std::clamp(static_cast<int>(std::lround(top_fraction * rows)), 0, rows);
}

double HeightAboveFloor(const geometry::StereoIntrinsics& g, double camera_height_m,
                        double pitch_rad, double v, double disparity_px) {
  const double s =
      g.baseline_m * ((v - g.cy_px) * std::cos(pitch_rad) + g.focal_px * std::sin(pitch_rad));
  return camera_height_m - s / disparity_px;
}

MetricBand MakeMetricBand(const HeightBandOptions& o, const geometry::StereoIntrinsics& g,
                          double camera_height_m, double pitch_rad) {
  MetricBand m;
  m.enabled = o.metric_enabled;
  const double c = std::cos(pitch_rad);
  m.s1 = g.baseline_m * c;
  m.s0 = g.baseline_m * (g.focal_px * std::sin(pitch_rad) - g.cy_px * c);
  m.a = camera_height_m - o.max_height_m;
  m.b = camera_height_m - o.min_height_m;
  return m;
}

DisparityInterval MetricBandInterval(const MetricBand& m, double v) {
  if (!m.enabled) return DisparityInterval::All();
  const double s = m.s0 + m.s1 * v;
  // Solve a <= s / d <= b for d > 0.
  if (s > 0.0) {
    if (m.b <= 0.0) return DisparityInterval::Empty();
    return {s / m.b, m.a > 0.0 ? s / m.a : kInf};
  }
  if (s < 0.0) {
    if (m.a >= 0.0) return DisparityInterval::Empty();
    return {s / m.a, m.b < 0.0 ? s / m.b : kInf};
  }
  return (m.a <= 0.0 && m.b >= 0.0) ? DisparityInterval{0.0, kInf} : DisparityInterval::Empty();
}

void ApplyHeightBand(const cv::Mat& src, int first_row, const MetricBand& band, cv::Mat& dst,
                     cv::Mat* removed) {
  if (src.type() != CV_32FC1 && src.type() != CV_8UC1) {
    throw std::invalid_argument("ApplyHeightBand: disparity must be CV_32FC1 or CV_8UC1");
  }
  dst.create(src.size(), src.type());
  if (removed) removed->create(src.size(), CV_8UC1);
  if (src.type() == CV_32FC1) {
    ApplyRows<float>(src, first_row, band, dst, removed);
  } else {
    ApplyRows<std::uint8_t>(src, first_row, band, dst, removed);
  }
}

}  // namespace xhmap::xh
