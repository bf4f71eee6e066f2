#include "services/obstacle/ukf/paper_experiment.h"
#include "services/common/geometry/angles.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace xhmap::ukf {
namespace {

using geometry::kPi;

// Uniform and Gaussian variates from the standardised mt19937_64 sequence,
// so runs are reproducible across standard libraries.
class Noise {
 public:
  explicit Noise(std::uint64_t seed) : engine_(seed) {}

  // Uniform in (0, 1), never 0.
  double Uniform() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }

  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double radius = std::sqrt(-2.0 * std::log(Uniform()));
    const double angle = 2.0 * kPi * Uniform();
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

double Noisy(const PaperExperimentOptions& o, double value, Noise* noise) {
  if (o.noise == NoiseModel::kGaussian) {
    return value * (1.0 + o.noise_fraction * noise->Gaussian());
  }
  return value * (1.0 + o.noise_fraction * (noise->Uniform() - 0.5));
}

}  // namespace

const char* ToString(NoiseModel noise) {
  return noise == NoiseModel::kGaussian ? "gaussian" : "uniform";
}

geometry::StereoIntrinsics PaperCamera(const PaperExperimentOptions& o) {
  return {o.disparity_px * o.depth_m / o.baseline_m, o.baseline_m, o.cx_px};
}

double PaperTruthLateral(const PaperExperimentOptions& o) {
  return (o.column_px - o.cx_px) * o.depth_m / PaperCamera(o).focal_px;
}

double RelativeNoiseStd(const PaperExperimentOptions& o) {
  return o.noise == NoiseModel::kGaussian ? o.noise_fraction : o.noise_fraction / std::sqrt(12.0);
}

PaperPrior MakePaperPrior(const PaperExperimentOptions& o, double d_px, double u_px) {
  const double s = RelativeNoiseStd(o);
  const Eigen::Matrix2d noise =
      Eigen::Vector2d(std::pow(s * d_px, 2), std::pow(s * u_px, 2)).asDiagonal();
  StereoPoint p;
  PaperPrior prior;
  if (!Triangulate(PaperCamera(o), StereoMeasurement(d_px, u_px), noise, &p)) {
    prior.x = Eigen::Vector2d(o.depth_m, PaperTruthLateral(o));
    prior.P = Eigen::Matrix2d::Identity();
    return prior;
  }
  prior.x = Eigen::Vector2d(p.z_m, p.x_m);
  // Diagonal, so xhmap-ukf-filter --p0 can start from the same prior; the
  // floor keeps it definite should the column noise vanish (u = 0).
  prior.P = (p.covariance.diagonal().array() + 1e-12).matrix().asDiagonal();
  return prior;
}

PaperRun RunPaperExperiment(const PaperExperimentOptions& o, std::uint64_t seed) {
  PaperRun run;
  const geometry::StereoIntrinsics camera = PaperCamera(o);
  run.truth_z_m = o.depth_m;
  run.truth_x_m = PaperTruthLateral(o);
  Noise noise(seed);
  ConstantPositionMeasurement h;
  h.camera = camera;
  const Eigen::Matrix2d Q = Eigen::Vector2d(o.q_z_m2, o.q_x_m2).asDiagonal();
  const Eigen::Matrix2d R = o.r_px2 * Eigen::Matrix2d::Identity();
  ConstantPositionFilter filter(o.sigma_points);
  for (int k = 0; k < o.steps; ++k) {
    // A disparity at or below 0 cannot be measured; such a draw (10 sigma for
    // 10% Gaussian noise) is drawn again.
    double d = Noisy(o, o.disparity_px, &noise);
    while (!(d > 0.0)) d = Noisy(o, o.disparity_px, &noise);
    const double u = Noisy(o, o.column_px, &noise);
    if (k == 0) {
      run.prior = MakePaperPrior(o, d, u);
      filter.Reset(run.prior.x, run.prior.P);
    }
    const double z = camera.focal_px * camera.baseline_m / d;
    run.d_px.push_back(d);
    run.u_px.push_back(u);
    run.raw_z_m.push_back(z);
    run.raw_x_m.push_back((u - camera.cx_px) * z / camera.focal_px);
    Status status = filter.Predict(ConstantPositionModel{}, 1.0, Q);
    if (status == Status::kOk) status = filter.Update(h, StereoMeasurement(d, u), R);
    if (status != Status::kOk) ++run.refused_steps;
    run.filtered_z_m.push_back(filter.state()[ConstantPositionModel::kZ]);
    run.filtered_x_m.push_back(filter.state()[ConstantPositionModel::kX]);
  }
  return run;
}

double SampleStandardDeviation(const std::vector<double>& values) {
  const std::size_t n = values.size();
  if (n < 2) return 0.0;
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(n);
  double sum = 0.0;
  for (double v : values) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(n - 1));
}

int LagFromRmse(const std::vector<double>& rmse, double band) {
  int lag = static_cast<int>(rmse.size());
  for (int k = static_cast<int>(rmse.size()) - 1; k >= 0 && rmse[k] <= band; --k) lag = k;
  return lag;
}

}  // namespace xhmap::ukf
