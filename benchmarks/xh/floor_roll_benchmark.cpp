// The floor's residual roll on a 640x480 frame of the demo scene (boxes on
// a floor, noisy disparities, the camera rolled 3 degrees and compensated
// with 5), 32-bit and 8-bit, and the pipeline with floor roll off and on.

#include <cmath>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_testing.h"
#include "services/obstacle/xh/floor_roll.h"
#include "services/obstacle/xh/pipeline.h"

namespace xhmap::xh {
namespace {

constexpr double kPitchRad = 0.1;
constexpr double kTrueRollRad = 0.0524;      // 3 degrees
constexpr double kMeasuredRollRad = 0.0873;  // 5 degrees: 2 degrees off

geometry::StereoIntrinsics Geometry() { return {486.0, 0.12, 319.5, 239.5}; }

// The exact band of the demo camera at kPitchRad.
FloorBand Band() {
  const geometry::StereoIntrinsics g = Geometry();
  FloorBand b;
  b.reference_disparity_px = 9.0;
  b.increment_rows_per_px = 0.6 / (g.baseline_m * std::cos(kPitchRad));
  b.base_row_px = g.cy_px - g.focal_px * std::tan(kPitchRad) + 9.0 * b.increment_rows_per_px;
  b.spread_rows = 6.0;
  return b;
}

const cv::Mat& Frame(bool bytes) {
  static const cv::Mat f32 = [] {
    scene::SceneOptions o = scene::testing::DemoCameraScene(kPitchRad, kTrueRollRad);
    o.boxes = {scene::testing::MakeBox(2.0, 0.6, 0.4, 0.5, 0.6),
               scene::testing::MakeBox(3.5, -1.0, 0.5, 0.8, 0.9)};
    o.noise.disparity_sigma_px = 0.25;
    o.noise.dropout_fraction = 0.05;
    return scene::Scene(o).Render(0.0).disparity;
  }();
  static const cv::Mat u8 = [] {
    cv::Mat out;
    f32.convertTo(out, CV_8U);
    return out;
  }();
  return bytes ? u8 : f32;
}

void BM_FloorRoll(benchmark::State& state, bool bytes) {
  const cv::Mat& frame = Frame(bytes);
  FloorRollEstimator estimator;
  const geometry::StereoIntrinsics g = Geometry();
  const ImageRotation applied = RollCompensation(kMeasuredRollRad, 0.0, g.cx_px, g.cy_px);
  const int first_row = FirstUsedRow(HeightBandOptions{}.top_fraction, frame.rows);
  FloorRollEstimate e;
  for (auto _ : state) {
    e = estimator.Estimate(frame, Band(), applied, first_row);
    benchmark::DoNotOptimize(e.residual_rad);
  }
  state.counters["ok"] = e.ok;

  state.counters["candidates"] = e.candidates;
  state.counters["inliers"] = e.inliers;
}

void BM_PipelineFloorRoll(benchmark::State& state, bool floor_roll) {
  const cv::Mat& frame = Frame(false);
  PipelineOptions o;
  o.calibration.band = Band();
  o.calibration.pitch_rad = kPitchRad;
  o.calibration.geometry = Geometry();
  o.floor_roll.enabled = floor_roll;
  Pipeline pipeline(o);
  const geometry::RollPitch tilt{kMeasuredRollRad, kPitchRad};
  for (auto _ : state) {
    const PipelineResult& r = pipeline.Process(frame, Geometry(), tilt);
    benchmark::DoNotOptimize(r.grid.data.data());
  }
}

BENCHMARK_CAPTURE(BM_FloorRoll, F32, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FloorRoll, U8, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PipelineFloorRoll, Off, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PipelineFloorRoll, On, true)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace xhmap::xh

BENCHMARK_MAIN();
