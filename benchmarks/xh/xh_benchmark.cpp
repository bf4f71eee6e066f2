// XH-map stage and whole obstacle pipeline on a 640x480 frame, with every
// kernel set this CPU runs, against the paper's OpenCV approach (a masking
// pass, then cv::calcHist per band) and a memcpy of the same frame. After
// the runs a summary prints the ratios,
// from the fastest repetition of each benchmark in CPU time (the machine may
// be busy, and wall time then also counts waiting for a core).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "services/camera/scene/scene.h"
#include "services/obstacle/xh/ground_profile.h"
#include "services/obstacle/xh/pipeline.h"
#include "services/obstacle/xh/reference_xh_stage.h"
#include "services/obstacle/xh/xh_stage.h"

namespace xhmap::xh {
namespace {

constexpr double kCameraHeightM = 0.6;
constexpr double kPitchRad = 0.1;
constexpr double kRolledRad = 0.0873;  // 5 degrees of roll to compensate

geometry::StereoIntrinsics Geometry() {
  return geometry::StereoIntrinsics{486.0, 0.12, 319.5, 239.5};
}

// The exact floor line of the benchmark camera, with a spread for noise.
FloorBand ExactBand() {
  const geometry::StereoIntrinsics g = Geometry();
  FloorBand b;
  b.reference_disparity_px = 9.0;
  b.increment_rows_per_px = kCameraHeightM / (g.baseline_m * std::cos(kPitchRad));
  b.base_row_px = g.cy_px - g.focal_px * std::tan(kPitchRad) +
                  b.reference_disparity_px * b.increment_rows_per_px;
  b.spread_rows = 6.0;
  return b;
}

// A floor with five obstacles between 1.8 and 5.5 m, noisy disparities.
scene::Frame RenderFrame(double roll_rad) {
  scene::SceneOptions o;
  o.camera.focal_px = Geometry().focal_px;
  o.camera.baseline_m = Geometry().baseline_m;
  o.mounting.height_m = kCameraHeightM;
  o.mounting.pitch_rad = kPitchRad;
  o.mounting.roll_rad = roll_rad;
  scene::Box box;
  box.center_m = {2.0, 0.6};
  box.size_m = {0.4, 0.5, 0.6};
  o.boxes.push_back(box);
  box.center_m = {3.5, -1.0};
  box.size_m = {0.5, 0.8, 0.9};
  o.boxes.push_back(box);
  box.center_m = {5.5, 1.2};
  box.size_m = {0.6, 0.6, 1.2};
  o.boxes.push_back(box);
  scene::Cylinder cyl;
  cyl.center_m = {2.8, -0.2};
  cyl.radius_m = 0.15;
  cyl.height_m = 1.0;
  o.cylinders.push_back(cyl);
  cyl.center_m = {4.5, 0.3};
  cyl.radius_m = 0.25;
  cyl.height_m = 0.5;
  o.cylinders.push_back(cyl);
  o.noise.disparity_sigma_px = 0.25;
  o.noise.dropout_fraction = 0.05;
  return scene::Scene(o).Render(0.0);
}

cv::Mat ToBytes(const cv::Mat& disparity) {
  cv::Mat out;
  disparity.convertTo(out, CV_8U);  // rounds and saturates
  return out;
}

const cv::Mat& Frame(bool bytes, bool rolled) {
  static const cv::Mat f32 = RenderFrame(0.0).disparity;
  static const cv::Mat u8 = ToBytes(f32);
  static const cv::Mat f32_rolled = RenderFrame(kRolledRad).disparity;
  static const cv::Mat u8_rolled = ToBytes(f32_rolled);
  if (rolled) return bytes ? u8_rolled : f32_rolled;
  return bytes ? u8 : f32;
}

PipelineOptions Options() {
  PipelineOptions o;
  o.camera_height_m = kCameraHeightM;
  o.calibration.band = ExactBand();
  o.calibration.pitch_rad = kPitchRad;
  o.calibration.geometry = Geometry();
  return o;
}

XhStageParams StageParams(const cv::Mat& frame, bool rolled) {
  const Pipeline pipeline(Options());
  return pipeline.StageParams(frame.size(), Geometry(),
                              geometry::RollPitch{rolled ? kRolledRad : 0.0, kPitchRad});
}

void BM_Memcpy(benchmark::State& state, bool bytes) {
  const cv::Mat& src = Frame(bytes, false);
  cv::Mat dst(src.size(), src.type());
  const std::size_t n = src.total() * src.elemSize();
  for (auto _ : state) {
    std::memcpy(dst.data, src.data, n);
    benchmark::DoNotOptimize(dst.data);
    benchmark::ClobberMemory();
  }
}

void BM_XHMap(benchmark::State& state, Kernels kernels, bool bytes, bool rolled) {
  const cv::Mat& frame = Frame(bytes, rolled);
  const XhStageParams params = StageParams(frame, rolled);
  XhStage stage(kernels);
  XhMap map;
  XhStageStats stats;
  for (auto _ : state) {
    stage.Run(frame, params, map, stats);
    benchmark::DoNotOptimize(map.counts.data());
  }
  state.counters["accepted"] = static_cast<double>(stats.accepted_pixels);
}

void BM_XHMapReference(benchmark::State& state, bool bytes) {
  const cv::Mat& frame = Frame(bytes, false);
  const XhStageParams params = StageParams(frame, false);
  ReferenceXhStage stage;
  XhMap map;
  XhStageStats stats;
  for (auto _ : state) {
    stage.Run(frame, params, map, stats);
    benchmark::DoNotOptimize(map.counts.data());
  }
}

// The paper's way with OpenCV: a masking pass over the used rows (floor
// band and metric band as whole-image cv::inRange with per-row bound
// images, made once outside the loop as a real implementation would cache
// them), then one cv::calcHist per band.
void BM_CalcHistBaseline(benchmark::State& state, bool bytes) {
  const cv::Mat& frame = Frame(bytes, false);
  const XhStageParams p = StageParams(frame, false);
  const XhMapLayout& l = p.layout;
  const cv::Rect used(0, p.first_row, frame.cols, frame.rows - p.first_row);
  const cv::Mat src = frame(used);
  cv::Mat floor_lo(src.size(), CV_32F), floor_hi(src.size(), CV_32F);
  cv::Mat keep_lo(src.size(), CV_32F), keep_hi(src.size(), CV_32F);
  for (int r = 0; r < src.rows; ++r) {
    const int v = r + p.first_row;
    const DisparityInterval f = FloorDisparityInterval(p.floor, v);
    const DisparityInterval k = MetricBandInterval(p.metric, v);
    floor_lo.row(r).setTo(std::max(f.lo, 1e-6));
    floor_hi.row(r).setTo(f.hi);
    keep_lo.row(r).setTo(std::max(k.lo, 1e-6));
    keep_hi.row(r).setTo(std::min(k.hi, 1e6));
  }
  if (bytes) {
    // Integer bounds for 8-bit input.
    for (cv::Mat* m : {&floor_lo, &keep_lo}) {
      cv::Mat t;
      m->convertTo(t, CV_32F);
      for (int r = 0; r < t.rows; ++r) {
        float* row = t.ptr<float>(r);
        for (int c = 0; c < t.cols; ++c) row[c] = std::ceil(row[c]);
      }
      t.convertTo(*m, CV_8U);
    }
    for (cv::Mat* m : {&floor_hi, &keep_hi}) {
      cv::Mat t = m->clone();
      for (int r = 0; r < t.rows; ++r) {
        float* row = t.ptr<float>(r);
        for (int c = 0; c < t.cols; ++c) row[c] = std::floor(std::min(row[c], 255.0f));
      }
      t.convertTo(*m, CV_8U);
    }
  }
  cv::Mat floor_mask, keep_mask, mask;
  const int hist_size[] = {l.bins()};
  const float range[] = {l.RangeLow(), l.RangeHigh()};
  const float* ranges[] = {range};
  const int channels[] = {0};
  std::vector<cv::Mat> hists(static_cast<std::size_t>(l.bands()));
  for (auto _ : state) {
    cv::inRange(src, floor_lo, floor_hi, floor_mask);
    cv::inRange(src, keep_lo, keep_hi, keep_mask);
    cv::bitwise_not(floor_mask, floor_mask);
    cv::bitwise_and(keep_mask, floor_mask, mask);
    for (int b = 0; b < l.bands(); ++b) {
      const cv::Rect roi(l.BandBegin(b), 0, l.BandEnd(b) - l.BandBegin(b), src.rows);
      const cv::Mat band = src(roi);
      const cv::Mat band_mask = mask(roi);
      cv::calcHist(&band, 1, channels, band_mask, hists[b], 1, hist_size, ranges);
    }
    benchmark::DoNotOptimize(hists[0].data);
  }
}

// The ground profile's estimate alone (floor.mode: profile), on the frame
// and with the band the pipeline gives it.
void BM_GroundProfile(benchmark::State& state, bool bytes, bool rolled) {
  const cv::Mat& frame = Frame(bytes, rolled);
  const XhStageParams params = StageParams(frame, rolled);
  const GroundFrame ground = ProfileFrame(params, Geometry(), kPitchRad);
  GroundProfileEstimator estimator{GroundProfileOptions{}};
  FloorRows rows;
  int segments = 0;
  for (auto _ : state) {
    segments = estimator.Estimate(frame, ground, rows).segments;
    benchmark::DoNotOptimize(rows.interval.data());
  }
  state.counters["segments"] = segments;
}

void BM_Pipeline(benchmark::State& state, Kernels kernels, bool bytes, bool rolled,
                 FloorMode floor_mode) {
  const cv::Mat& frame = Frame(bytes, rolled);
  PipelineOptions options = Options();
  options.kernels = kernels;
  options.floor_mode = floor_mode;
  Pipeline pipeline(options);
  const geometry::RollPitch tilt{rolled ? kRolledRad : 0.0, kPitchRad};
  std::size_t detections = 0;
  for (auto _ : state) {
    const PipelineResult& r = pipeline.Process(frame, Geometry(), tilt);
    detections = r.detections.size();
    benchmark::DoNotOptimize(r.grid.data.data());
  }
  state.counters["detections"] = static_cast<double>(detections);
}

constexpr int kRepetitions = 7;

void Configure(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMicrosecond)->Repetitions(kRepetitions)->ReportAggregatesOnly(false);
  b->MinTime(0.05);
}

// The frames the XH stage and the pipeline run on, as name suffixes.
struct FrameKind {
  const char* name;
  bool bytes;
  bool rolled;
};
constexpr FrameKind kFrameKinds[] = {{"F32", false, false},
                                     {"U8", true, false},
                                     {"RolledF32", false, true},
                                     {"RolledU8", true, true}};

// Baselines once; the XH stage and the pipeline once per kernel set, named
// BM_XHMap/<frame>/<set>.
void RegisterBenchmarks() {
  Configure(benchmark::RegisterBenchmark("BM_Memcpy/F32", BM_Memcpy, false));
  Configure(benchmark::RegisterBenchmark("BM_Memcpy/U8", BM_Memcpy, true));
  Configure(benchmark::RegisterBenchmark("BM_XHMapReference/F32", BM_XHMapReference, false));
  Configure(benchmark::RegisterBenchmark("BM_CalcHistBaseline/F32", BM_CalcHistBaseline, false));
  Configure(benchmark::RegisterBenchmark("BM_CalcHistBaseline/U8", BM_CalcHistBaseline, true));
  for (const FrameKind& f : kFrameKinds) {
    Configure(benchmark::RegisterBenchmark(("BM_GroundProfile/" + std::string(f.name)).c_str(),
                                           BM_GroundProfile, f.bytes, f.rolled));
  }
  for (const Kernels k : SupportedKernels()) {
    for (const FrameKind& f : kFrameKinds) {
      const std::string suffix = std::string(f.name) + "/" + KernelsName(k);
      Configure(benchmark::RegisterBenchmark(("BM_XHMap/" + suffix).c_str(), BM_XHMap, k, f.bytes,
                                             f.rolled));
      Configure(benchmark::RegisterBenchmark(("BM_Pipeline/" + suffix).c_str(), BM_Pipeline, k,
                                             f.bytes, f.rolled, FloorMode::kCalibrated));
      // The ground profile (floor.mode: profile) against the calibrated band.
      Configure(benchmark::RegisterBenchmark(("BM_PipelineProfile/" + suffix).c_str(), BM_Pipeline,
                                             k, f.bytes, f.rolled, FloorMode::kProfile));
    }
  }
}

// Console output as usual, plus the fastest repetition of every benchmark.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  SummaryReporter() : benchmark::ConsoleReporter(OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration || run.iterations == 0) continue;
      // CPU time: on a shared machine wall time also counts waiting for a core.
      const double us = 1e6 * run.cpu_accumulated_time / static_cast<double>(run.iterations);
      const std::string& name = run.run_name.function_name;
      auto it = best_.find(name);
      if (it == best_.end() || us < it->second) best_[name] = us;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  double Best(const std::string& name) const {
    auto it = best_.find(name);
    return it == best_.end() ? 0.0 : it->second;
  }

 private:
  std::map<std::string, double> best_;
};

void PrintRatio(const SummaryReporter& r, const std::string& a, const std::string& b,
                const char* note) {
  const double ta = r.Best(a);
  const double tb = r.Best(b);
  if (ta <= 0.0 || tb <= 0.0) return;
  std::printf("ratio %s / %s = %.2f  (%.1f us / %.1f us; %s)\n", a.c_str(), b.c_str(), ta / tb, ta,
              tb, note);
}

// Per kernel set: the targets' ratios to the baselines, rolled against
// upright, the set against the portable loops, and the pipeline's time.
void PrintSummary(const SummaryReporter& r) {
  std::printf("\nsummary (fastest repetition of each benchmark, CPU time):\n");
  std::printf("kernels the services use here (kBest): %s\n",
              KernelsName(ResolveKernels(Kernels::kBest)));
  PrintRatio(r, "BM_XHMapReference/F32",
             "BM_XHMap/F32/" + std::string(KernelsName(ResolveKernels(Kernels::kBest))),
             "fused vs plain stages, best kernels");
  for (const Kernels k : SupportedKernels()) {
    const std::string set = KernelsName(k);
    std::printf("kernels %s:\n", set.c_str());
    for (const char* t : {"F32", "U8"}) {
      const std::string xh = "BM_XHMap/" + std::string(t) + "/";
      PrintRatio(r, "BM_CalcHistBaseline/" + std::string(t), xh + set, "target >= 3");
      PrintRatio(r, xh + set, "BM_Memcpy/" + std::string(t), "target <= 12");
      PrintRatio(r, "BM_XHMap/Rolled" + std::string(t) + "/" + set, xh + set,
                 "roll 5 degrees vs upright");
      if (k != Kernels::kPortable) {
        PrintRatio(r, xh + "portable", xh + set, "portable loops vs this set");
      }
    }
    for (const FrameKind& f : kFrameKinds) {
      const std::string name = "BM_Pipeline/" + std::string(f.name) + "/" + set;
      const double us = r.Best(name);
      if (us > 0.0) {
        std::printf("%s = %.1f us per frame (target < %s us)\n", name.c_str(), us,
                    f.rolled ? "140" : "100");
      }
      PrintRatio(r, "BM_PipelineProfile/" + std::string(f.name) + "/" + set, name,
                 "ground profile vs calibrated band, target <= 1.15");
    }
  }
}

}  // namespace
}  // namespace xhmap::xh

int main(int argc, char** argv) {
  // Repetitions of different benchmarks are interleaved so that a busy
  // spell of the machine does not land on one side of a ratio.
  std::vector<char*> args(argv, argv + argc);
  std::string interleave = "--benchmark_enable_random_interleaving=true";
  args.insert(args.begin() + 1, interleave.data());
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  xhmap::xh::RegisterBenchmarks();
  xhmap::xh::SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  xhmap::xh::PrintSummary(reporter);
  benchmark::Shutdown();
  return 0;
}
