// Throughput of the camera core on a rendered 640x480 pair. Baselines in the
// same run: copying the pair and remapping it (rectification). Prints frames
// per second and the ratios to the baselines after the benchmark table.

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_testing.h"
#include "services/camera/stereo/rectifier.h"
#include "services/camera/stereo/stereo_matcher.h"

namespace xhmap::stereo {
namespace {

// The demo's geometry with three obstacles between 2 and 4 m.
const scene::Frame& Pair() {
  static const scene::Frame frame = [] {
    scene::SceneOptions o = scene::testing::DemoCameraScene(0.1);
    o.boxes = {scene::testing::MakeBox(2.2, 0.5, 0.4, 0.5, 0.8),
               scene::testing::MakeBox(4.0, -0.6, 0.5, 0.6, 1.0)};
    o.cylinders = {scene::testing::MakeCylinder(3.0, -0.1, 0.2, 0.6)};
    return scene::Scene(o).Render(0.0, true);
  }();
  return frame;
}

// Slightly rotated rectification with lens distortion, like a real rig.
StereoCalibration BenchCalibration() {
  StereoCalibration c = IdentityCalibration(geometry::StereoCamera{});
  c.d1 = (cv::Mat_<double>(1, 5) << -0.28, 0.09, 0.0004, -0.0003, 0.0);
  c.d2 = (cv::Mat_<double>(1, 5) << -0.27, 0.08, -0.0003, 0.0005, 0.0);
  cv::Rodrigues(cv::Vec3d(0.004, -0.007, 0.002), c.r1);
  cv::Rodrigues(cv::Vec3d(-0.003, 0.005, -0.001), c.r2);
  return c;
}

MatcherOptions Bm() { return MatcherOptions{}; }

MatcherOptions Sgbm(SgbmMode mode) {
  MatcherOptions o;
  o.algorithm = MatcherAlgorithm::kSemiGlobal;
  o.block_size = 5;
  o.pre_filter_cap = 63;
  o.sgbm_mode = mode;
  return o;
}

void BM_CopyPair(benchmark::State& state) {
  const scene::Frame& pair = Pair();
  cv::Mat left(pair.left.size(), CV_8UC1), right(pair.right.size(), CV_8UC1);
  for (auto _ : state) {
    pair.left.copyTo(left);
    pair.right.copyTo(right);
    benchmark::DoNotOptimize(left.data);
    benchmark::DoNotOptimize(right.data);
  }
}

void BM_RectifyPair(benchmark::State& state) {
  const scene::Frame& pair = Pair();
  const Rectifier rectifier(BenchCalibration());
  cv::Mat left, right;
  for (auto _ : state) {
    rectifier.Rectify(pair.left, pair.right, &left, &right);
    benchmark::DoNotOptimize(left.data);
  }
}

void Match(benchmark::State& state, const MatcherOptions& options) {
  const scene::Frame& pair = Pair();
  StereoMatcher matcher(options);
  cv::Mat disparity;
  for (auto _ : state) {
    matcher.Compute(pair.left, pair.right, &disparity);
    benchmark::DoNotOptimize(disparity.data);
  }
}

void BM_StereoBM(benchmark::State& state) { Match(state, Bm()); }
void BM_StereoSGBM(benchmark::State& state) { Match(state, Sgbm(SgbmMode::kSgbm)); }
void BM_StereoSGBM3Way(benchmark::State& state) { Match(state, Sgbm(SgbmMode::kSgbm3Way)); }

// What the camera service does per raw frame: rectify, then StereoBM.
void BM_RectifyAndStereoBM(benchmark::State& state) {
  const scene::Frame& pair = Pair();
  const Rectifier rectifier(BenchCalibration());
  StereoMatcher matcher(Bm());
  cv::Mat left, right, disparity;
  for (auto _ : state) {
    rectifier.Rectify(pair.left, pair.right, &left, &right);
    matcher.Compute(left, right, &disparity);
    benchmark::DoNotOptimize(disparity.data);
  }
}

// OpenCV parallelises the matchers: wall-clock time is what counts.
BENCHMARK(BM_CopyPair)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RectifyPair)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StereoBM)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StereoSGBM)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StereoSGBM3Way)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RectifyAndStereoBM)->UseRealTime()->Unit(benchmark::kMillisecond);

// Console output as usual, and each run's wall time kept for the summary.
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration || run.iterations == 0) continue;
      seconds_.emplace_back(run.run_name.function_name,
                            run.real_accumulated_time / static_cast<double>(run.iterations));
    }
    ConsoleReporter::ReportRuns(runs);
  }
  // (benchmark, wall time per iteration [s]) in run order.
  const std::vector<std::pair<std::string, double>>& seconds() const { return seconds_; }

 private:
  std::vector<std::pair<std::string, double>> seconds_;
};

void PrintSummary(const std::vector<std::pair<std::string, double>>& s) {
  const auto find = [&](const std::string& name) {
    for (const auto& [n, seconds] : s) {
      if (n == name) return seconds;
    }
    return 0.0;
  };
  std::printf("\n640x480, cv::getNumThreads() = %d\n", cv::getNumThreads());
  for (const auto& [name, seconds] : s) {
    std::printf("%-24s %9.3f ms  %8.1f fps\n", name.c_str(), seconds * 1e3, 1.0 / seconds);
  }
  const double copy = find("BM_CopyPair");
  const double remap = find("BM_RectifyPair");
  for (const char* name :
       {"BM_StereoBM", "BM_StereoSGBM", "BM_StereoSGBM3Way", "BM_RectifyAndStereoBM"}) {
    const double t = find(name);
    if (t <= 0.0) continue;
    if (copy > 0.0) std::printf("ratio %s/BM_CopyPair = %.1f\n", name, t / copy);
    if (remap > 0.0) std::printf("ratio %s/BM_RectifyPair = %.1f\n", name, t / remap);
  }
  const double bm = find("BM_StereoBM");
  if (bm > 0.0) {
    std::printf("StereoBM target 30 fps: %s (%.1f fps)\n", 1.0 / bm >= 30.0 ? "met" : "NOT met",
                1.0 / bm);
  }
}

}  // namespace
}  // namespace xhmap::stereo

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  xhmap::stereo::CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  xhmap::stereo::PrintSummary(reporter.seconds());
  return 0;
}
