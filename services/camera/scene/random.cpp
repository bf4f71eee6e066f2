#include "services/camera/scene/random.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "services/common/geometry/angles.h"

namespace xhmap::scene {
namespace {

using geometry::kPi;

// Standard normal cumulative distribution.
double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

}  // namespace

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

void AddDisparityNoise(const NoiseOptions& noise, std::uint64_t seed, cv::Mat& disparity) {
  if (noise.disparity_sigma_px <= 0.0 && noise.dropout_fraction <= 0.0) return;
  std::mt19937_64 rng(seed);
  const std::vector<float>& normal = NormalTable();
  const auto sigma = static_cast<float>(noise.disparity_sigma_px);
  const double dropout_threshold = noise.dropout_fraction * 4294967296.0;  // 2^32
  for (int v = 0; v < disparity.rows; ++v) {
    float* row = disparity.ptr<float>(v);
    for (int u = 0; u < disparity.cols; ++u) {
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

}  // namespace xhmap::scene
