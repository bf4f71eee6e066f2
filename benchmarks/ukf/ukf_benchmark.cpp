// UKF and tracker benchmarks. After the runs, prints the figures against
// baselines measured in the same run:
//   paper UKF step (2 states, predict + update) vs. the measurement model
//   evaluated 2n+1 = 5 times and vs. a linear Kalman filter step;
//   tracker frame (50 tracks, 50 detections) vs. 50 constant-velocity UKF steps.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/LU>

#include "services/obstacle/tracking/tracker.h"
#include "services/obstacle/ukf/stereo_models.h"

namespace {

using xhmap::ukf::ConstantPositionFilter;
using xhmap::ukf::ConstantPositionMeasurement;
using xhmap::ukf::ConstantPositionModel;
using xhmap::ukf::ConstantVelocityFilter;
using xhmap::ukf::ConstantVelocityMeasurement;
using xhmap::ukf::ConstantVelocityModel;

constexpr double kFrameDt = 1.0 / 15.0;
const xhmap::geometry::StereoIntrinsics kPaperCamera{1774.6155, 0.12, 0.0};
const xhmap::geometry::StereoIntrinsics kCamera{486.0, 0.12, 319.5};

// A few measurements around the paper's d = 147.7, u = 17.5, cycled.
const Eigen::Vector2d kMeasurements[4] = {
    {147.7, 17.5}, {151.2, 18.1}, {144.9, 16.8}, {148.3, 17.9}};

void BM_PaperUkfStep(benchmark::State& state) {
  ConstantPositionFilter filter;
  filter.Reset(Eigen::Vector2d(1.44, 0.0142), Eigen::Vector2d(1e-2, 1e-5).asDiagonal());
  ConstantPositionMeasurement h;
  h.camera = kPaperCamera;
  const Eigen::Matrix2d Q = 2e-7 * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d R = 0.1 * Eigen::Matrix2d::Identity();
  int i = 0;
  for (auto _ : state) {
    filter.Predict(ConstantPositionModel{}, 1.0, Q);
    filter.Update(h, kMeasurements[i++ & 3], R);
    benchmark::DoNotOptimize(filter.state().data());
  }
}
BENCHMARK(BM_PaperUkfStep);

// Baseline: the stereo measurement model on 2n + 1 = 5 points.
void BM_MeasurementModelTimes5(benchmark::State& state) {
  ConstantPositionMeasurement h;
  h.camera = kPaperCamera;
  Eigen::Vector2d x(1.44, 0.0142);
  for (auto _ : state) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int k = 0; k < 5; ++k) {
      Eigen::Vector2d y;
      benchmark::DoNotOptimize(x.data());
      h(x, &y);
      sum += y;
    }
    benchmark::DoNotOptimize(sum.data());
  }
}
BENCHMARK(BM_MeasurementModelTimes5);

// Baseline: a linear 2-state Kalman filter step with H the measurement
// Jacobian at the paper's point.
void BM_LinearKalmanStep(benchmark::State& state) {
  Eigen::Vector2d x(1.44, 0.0142);
  Eigen::Matrix2d P = Eigen::Vector2d(1e-2, 1e-5).asDiagonal();
  const Eigen::Matrix2d Q = 2e-7 * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d R = 0.1 * Eigen::Matrix2d::Identity();
  Eigen::Matrix2d H;
  H << -147.7 / 1.44, 0.0, -17.5 / 1.44, 1774.6155 / 1.44;
  const Eigen::Vector2d y0 = H * x;
  int i = 0;
  for (auto _ : state) {
    P += Q;
    const Eigen::Matrix2d S = H * P * H.transpose() + R;
    const Eigen::Matrix2d K = P * H.transpose() * S.inverse();
    x += K * (kMeasurements[i++ & 3] - kMeasurements[0] + y0 - H * x);
    P -= K * S * K.transpose();
    benchmark::DoNotOptimize(x.data());
    benchmark::DoNotOptimize(P.data());
  }
}
BENCHMARK(BM_LinearKalmanStep);

void BM_ConstantVelocityUkfStep(benchmark::State& state) {
  ConstantVelocityFilter filter;
  filter.Reset(Eigen::Vector4d(0.5, 4.0, 0.0, 0.0),
               Eigen::Vector4d(1e-2, 5e-2, 1.0, 1.0).asDiagonal());
  ConstantVelocityMeasurement h;
  h.camera = kCamera;
  const Eigen::Matrix4d Q = xhmap::ukf::ConstantVelocityProcessNoise(kFrameDt, 1.0, 1.0);
  const Eigen::Matrix2d R = Eigen::Vector2d(0.25, 4.0).asDiagonal();
  const Eigen::Vector2d ys[4] = {{14.6, 380.2}, {14.4, 379.1}, {14.7, 381.0}, {14.5, 380.0}};
  int i = 0;
  for (auto _ : state) {
    filter.Predict(ConstantVelocityModel{}, kFrameDt, Q);
    filter.Update(h, ys[i++ & 3], R);
    benchmark::DoNotOptimize(filter.state().data());
  }
}
BENCHMARK(BM_ConstantVelocityUkfStep);

// 50 static obstacles on a 10 x 5 grid, every one detected every frame with
// noise (256 precomputed frames, cycled), so 50 tracks meet 50 detections.
void BM_Tracker50x50(benchmark::State& state) {
  constexpr int kFrames = 256;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  std::vector<std::vector<xhmap::tracking::Detection>> frames(kFrames);
  for (auto& frame : frames) {
    for (int i = 0; i < 10; ++i) {
      for (int j = 0; j < 5; ++j) {
        const double x = -2.25 + 0.5 * i;
        const double z = 2.0 + 1.0 * j;
        frame.push_back({kCamera.focal_px * x / z + kCamera.cx_px + 1.5 * normal(rng),
                         kCamera.focal_px * kCamera.baseline_m / z + 0.3 * normal(rng), 0.4, 0.4,
                         100});
      }
    }
  }
  xhmap::tracking::TrackerOptions options;
  options.disparity_std_px = 0.3;
  options.column_std_px = 1.5;
  xhmap::tracking::Tracker tracker(options);
  long frame = 0;
  for (int k = 0; k < 20; ++k, ++frame) {
    tracker.Step(frame * kFrameDt, kCamera, frames[frame % kFrames]);
  }
  int tracks = 0;
  for (auto _ : state) {
    const auto r = tracker.Step(frame * kFrameDt, kCamera, frames[frame % kFrames]);
    benchmark::DoNotOptimize(r);
    ++frame;
  }
  for (const auto& t : tracker.tracks()) tracks += t.confirmed ? 1 : 0;
  state.counters["confirmed_tracks"] = tracks;
}
BENCHMARK(BM_Tracker50x50)->Unit(benchmark::kMicrosecond);

// Keeps the real time per iteration [ns] of every benchmark it prints.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  // Colours only on a terminal.
  RecordingReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_ColorTabular : OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration || run.error_occurred) continue;
      const double seconds =
          run.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
      ns_[run.benchmark_name()] = seconds * 1e9;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  // NaN when the benchmark did not run (e.g. filtered out).
  double Ns(const std::string& name) const {
    const auto it = ns_.find(name);
    return it == ns_.end() ? NAN : it->second;
  }

 private:
  std::map<std::string, double> ns_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  const double ukf = reporter.Ns("BM_PaperUkfStep");
  const double h5 = reporter.Ns("BM_MeasurementModelTimes5");
  const double kf = reporter.Ns("BM_LinearKalmanStep");
  const double cv = reporter.Ns("BM_ConstantVelocityUkfStep");
  const double tracker = reporter.Ns("BM_Tracker50x50");
  std::printf("\npaper UKF step (2 states, predict + update): %.1f ns (target < 1000 ns)\n", ukf);
  std::printf("ratio paper_ukf_step/measurement_model_x5 = %.2f\n", ukf / h5);
  std::printf("ratio paper_ukf_step/linear_kf_step = %.2f\n", ukf / kf);
  std::printf("tracker frame (50 tracks x 50 detections): %.1f us\n", tracker / 1e3);
  std::printf("ratio tracker_50x50/(50 x cv_ukf_step) = %.2f\n", tracker / (50.0 * cv));
  return 0;
}
