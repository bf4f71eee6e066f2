// Rendering cost of the synthetic scene, against copying one 640x480 float
// frame (the least any producer of a disparity frame pays) measured in the
// same run.
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "services/camera/scene/scene.h"
#include "services/common/geometry/angles.h"

namespace xhmap::scene {
namespace {

// The demo scene (config/scenes/demo.yaml) built in code.
SceneOptions DemoOptions() {
  SceneOptions o;
  o.camera = geometry::StereoCamera{{486.0, 0.12, 319.5, 239.5}, 640, 480};
  o.mounting = geometry::CameraMounting{0.6, 0.1, 0.0};
  o.max_range_m = 12.0;
  o.noise = NoiseOptions{0.15, 0.02, 2.0, 1};
  Box crate;
  crate.center_m = {2.2, 0.5};
  crate.size_m = {0.4, 0.4, 0.5};
  crate.yaw_rad = 0.349;
  Box walker;
  walker.center_m = {3.2, -1.5};
  walker.size_m = {0.3, 0.5, 1.2};
  walker.velocity_mps = {0.0, 0.1};
  o.boxes = {crate, walker};
  o.cylinders = {Cylinder{{4.5, -0.3}, 0.2, 0.8, {0.0, 0.0}},
                 Cylinder{{5.8, 2.0}, 0.25, 1.0, {-0.1, 0.0}}};
  return o;
}

void BM_CopyFrame(benchmark::State& state) {
  const cv::Mat src(480, 640, CV_32FC1, cv::Scalar(1.0f));
  cv::Mat dst(480, 640, CV_32FC1);
  for (auto _ : state) {
    std::memcpy(dst.data, src.data, src.total() * src.elemSize());
    benchmark::DoNotOptimize(dst.data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CopyFrame);

// Renders a frame of 'scene' per iteration, 30 frames a second of scene
// time, with or without the camera images.
void RenderFrames(benchmark::State& state, const Scene& scene, bool with_images) {
  Frame frame;
  double t = 0.0;
  for (auto _ : state) {
    scene.RenderInto(t, with_images, frame);
    benchmark::DoNotOptimize(frame.disparity.data);
    benchmark::DoNotOptimize(frame.right.data);
    t += 1.0 / 30.0;
  }
}

void BM_RenderDisparity(benchmark::State& state) {
  SceneOptions o = DemoOptions();
  if (state.range(0) == 0) o.noise = NoiseOptions{};
  RenderFrames(state, Scene(o), false);
}
BENCHMARK(BM_RenderDisparity)->Arg(0)->Arg(1)->ArgName("noise")->Unit(benchmark::kMillisecond);

// The demo scene on a shaped floor, without noise: arg 0 a 5 deg ramp up
// from 3 m (config/scenes/ramp_up.yaml), 1 a 0.12 m kerb at 3 m, 2 both with
// a cross slope and a drop-off at 8 m.
void BM_RenderShapedFloor(benchmark::State& state) {
  SceneOptions o = DemoOptions();
  o.noise = NoiseOptions{};
  constexpr double kFiveDeg = 5.0 * geometry::kRadPerDeg;
  if (state.range(0) == 0) o.ground.segments = {FloorSegment{3.0, kFiveDeg, 0.0}};
  if (state.range(0) == 1) o.ground.segments = {FloorSegment{3.0, 0.0, 0.12}};
  if (state.range(0) == 2) {
    o.ground.segments = {FloorSegment{3.0, kFiveDeg, 0.0}, FloorSegment{5.0, 0.0, 0.12}};
    o.ground.cross_slope_rad = 0.5 * kFiveDeg;
    o.ground.end_x_m = 8.0;
  }
  RenderFrames(state, Scene(o), false);
}
BENCHMARK(BM_RenderShapedFloor)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("floor")
    ->Unit(benchmark::kMillisecond);

// The demo scene with the camera rolling +-5 deg at 2 Hz.
void BM_RenderRollingCamera(benchmark::State& state) {
  SceneOptions o = DemoOptions();
  o.noise = NoiseOptions{};
  o.roll_motion = RollMotion{5.0 * geometry::kRadPerDeg, 2.0, 0.0};
  RenderFrames(state, Scene(o), false);
}
BENCHMARK(BM_RenderRollingCamera)->Unit(benchmark::kMillisecond);

void BM_RenderWithImages(benchmark::State& state) {
  RenderFrames(state, Scene(DemoOptions()), true);
}
BENCHMARK(BM_RenderWithImages)->Unit(benchmark::kMillisecond);

// Console output plus a record of the real time per iteration of each run.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  RecordingReporter() : ConsoleReporter(OO_None) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Iteration) {
        times_ns_[run.benchmark_name()] = run.GetAdjustedRealTime() *
                                          benchmark::GetTimeUnitMultiplier(benchmark::kNanosecond) /
                                          benchmark::GetTimeUnitMultiplier(run.time_unit);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  const std::map<std::string, double>& times_ns() const { return times_ns_; }

 private:
  std::map<std::string, double> times_ns_;
};

}  // namespace
}  // namespace xhmap::scene

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  xhmap::scene::RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto& t = reporter.times_ns();
  const auto base = t.find("BM_CopyFrame");
  if (base == t.end()) return 0;
  for (const auto& [name, ns] : t) {
    if (name == base->first) continue;
    std::printf("ratio %s/BM_CopyFrame = %.1f (%.2f ms per frame)\n", name.c_str(),
                ns / base->second, ns * 1e-6);
  }
  benchmark::Shutdown();
  return 0;
}
