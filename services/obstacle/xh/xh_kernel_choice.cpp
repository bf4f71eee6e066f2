// Which of the AVX-512 and AVX2 kernel sets this CPU runs faster: a
// measurement at the first use of Kernels::kBest. On an AMD EPYC that runs
// 512-bit operations as two 256-bit halves the AVX2 kernels measured as
// fast as the AVX-512 ones or faster; a CPU with full-width 512-bit units
// may well differ.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>

#include <opencv2/core.hpp>

#include "services/obstacle/xh/xh_stage.h"
#include "services/obstacle/xh/xh_stage_internal.h"

namespace xhmap::xh::internal {
namespace {

constexpr int kWidth = 640;
constexpr int kRows = 480;
constexpr int kRounds = 7;  // the sets take turns; each keeps its fastest run

// Deterministic noise in [-0.5, 0.5) from a pixel's index.
float Noise(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return static_cast<float>(x >> 8) * (1.0f / 16777216.0f) - 0.5f;
}

// A frame like a camera's: floor over the lower rows with 0.25 px of noise,
// four obstacles of constant disparity, 5 % of pixels without a match; and
// the stage parameters the pipeline would give it.
cv::Mat TrialFrame(XhStageParams& p) {
  p.layout = XhMapLayout(XhMapOptions{}, kWidth);
  p.floor.reference_disparity_px = 9.0;
  p.floor.base_row_px = 300.0;
  p.floor.increment_rows_per_px = 5.0;
  p.floor.spread_rows = 4.0;
  p.metric = MakeMetricBand(HeightBandOptions{},
                            geometry::StereoIntrinsics{486.0, 0.12, 319.5, 239.5}, 0.6, 0.1);
  p.first_row = FirstUsedRow(HeightBandOptions{}.top_fraction, kRows);
  struct Box {
    int u0, u1, v0, v1;
    float d;
  };
  constexpr Box kBoxes[] = {{100, 160, 200, 330, 20.0f},
                            {300, 340, 230, 300, 14.0f},
                            {420, 500, 150, 360, 28.0f},
                            {560, 600, 240, 290, 11.0f}};
  cv::Mat frame(kRows, kWidth, CV_32FC1, cv::Scalar(0.0f));
  for (int v = 0; v < kRows; ++v) {
    float* row = frame.ptr<float>(v);
    const float floor_d = static_cast<float>(FloorDisparityAtRow(p.floor, v));
    for (int u = 0; u < kWidth; ++u) {
      const std::uint32_t i = static_cast<std::uint32_t>(v * kWidth + u);
      float d = floor_d > 1.0f ? floor_d + 0.5f * Noise(i) : 0.0f;
      for (const Box& b : kBoxes) {
        if (u >= b.u0 && u < b.u1 && v >= b.v0 && v < b.v1) d = b.d + 0.5f * Noise(i);
      }
      row[u] = Noise(i ^ 0x9e3779b9U) < -0.45f ? 0.0f : d;
    }
  }
  return frame;
}

// Microseconds of one XhStage::Run, the fastest of a few.
double RunMicros(XhStage& stage, const cv::Mat& frame, const XhStageParams& p, XhMap& map) {
  XhStageStats stats;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 2; ++i) {
    const auto start = std::chrono::steady_clock::now();
    stage.Run(frame, p, map, stats);
    const std::chrono::duration<double, std::micro> took = std::chrono::steady_clock::now() - start;
    best = std::min(best, took.count());
  }
  return best;
}

}  // namespace

Kernels PickFaster(Kernels wide, double wide_us, Kernels narrow, double narrow_us) {
  return wide_us < kWideWinsBelow * narrow_us ? wide : narrow;
}

Kernels MeasureFaster(Kernels wide, Kernels narrow) {
  XhStageParams p;
  const cv::Mat f32 = TrialFrame(p);
  cv::Mat u8;
  f32.convertTo(u8, CV_8U);
  XhStage stages[2] = {XhStage(wide), XhStage(narrow)};
  XhMap map;
  double best[2][2];  // [set][type]
  for (int s = 0; s < 2; ++s) {
    RunMicros(stages[s], f32, p, map);  // first runs allocate
    RunMicros(stages[s], u8, p, map);
    best[s][0] = best[s][1] = std::numeric_limits<double>::infinity();
  }
  for (int round = 0; round < kRounds; ++round) {
    for (int s = 0; s < 2; ++s) {
      best[s][0] = std::min(best[s][0], RunMicros(stages[s], f32, p, map));
      best[s][1] = std::min(best[s][1], RunMicros(stages[s], u8, p, map));
    }
  }
  return PickFaster(wide, best[0][0] + best[0][1], narrow, best[1][0] + best[1][1]);
}

}  // namespace xhmap::xh::internal
