#ifndef XHMAP_UKF_PAPER_EXPERIMENT_H_
#define XHMAP_UKF_PAPER_EXPERIMENT_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "services/obstacle/ukf/sigma_points.h"
#include "services/obstacle/ukf/stereo_models.h"

// The experiment of the paper's section 2.5: a static point seen through noisy
// stereo measurements, filtered with the constant-position UKF.
namespace xhmap::ukf {

enum class NoiseModel {
  // d and u each get Gaussian noise of standard deviation fraction * value.
  kGaussian,
  // d and u each get value * U(-fraction / 2, +fraction / 2): a band of the
  // given width, standard deviation fraction / sqrt(12) of the value.
  kUniform,
};

const char* ToString(NoiseModel noise);

struct PaperExperimentOptions {
  double disparity_px = 147.7;  // true d [px]
  double column_px = 17.5;      // true u [px]
  double depth_m = 1.4418;      // true Z [m]; with d it fixes f B = d Z
  double baseline_m = 0.12;     // B [m]; then f = d Z / B [px]
  double cx_px = 0.0;           // the paper's u = f X / Z has no principal point
  NoiseModel noise = NoiseModel::kGaussian;
  double noise_fraction = 0.1;
  double r_px2 = 0.1;    // R = r I [px^2], the paper's "R"
  double q_z_m2 = 2e-7;  // Q diagonal [m^2] per step
  double q_x_m2 = 2e-7;
  int steps = 100;
  SigmaPointOptions sigma_points;  // Simon's, as in the paper
};

// f = d Z / B, B, cx.
geometry::StereoIntrinsics PaperCamera(const PaperExperimentOptions& options);

// X = (u - cx) Z / f [m].
double PaperTruthLateral(const PaperExperimentOptions& options);

// Relative standard deviation of one measurement (fraction or fraction / sqrt 12).
double RelativeNoiseStd(const PaperExperimentOptions& options);

// Initial state and covariance: the first measurement triangulated, with the
// diagonal of J Rn J^T for the simulated noise Rn = diag((s d1)^2, (s u1)^2),
// s = RelativeNoiseStd(). (The filter's R is the tuning value, not Rn.)
struct PaperPrior {
  Eigen::Vector2d x;  // [Z, X]
  Eigen::Matrix2d P;
};
PaperPrior MakePaperPrior(const PaperExperimentOptions& options, double d_px, double u_px);

struct PaperRun {
  double truth_z_m = 0.0;
  double truth_x_m = 0.0;
  std::vector<double> d_px, u_px;        // noisy measurements
  std::vector<double> raw_z_m, raw_x_m;  // their triangulation
  std::vector<double> filtered_z_m, filtered_x_m;
  PaperPrior prior;
  int refused_steps = 0;  // steps whose update the filter refused
};

// One run; the same seed gives the same numbers on every platform (the
// noise comes from std::mt19937_64 through its own Gaussian transform).
// Each step is one predict + update, the first one included.
PaperRun RunPaperExperiment(const PaperExperimentOptions& options, std::uint64_t seed);

// Sample standard deviation (n - 1); 0 for fewer than 2 values.
double SampleStandardDeviation(const std::vector<double>& values);

// Convergence lag: the first step k such that rmse[j] <= band for every
// j >= k; rmse.size() if the last value is above the band.
int LagFromRmse(const std::vector<double>& rmse, double band);

}  // namespace xhmap::ukf

#endif  // XHMAP_UKF_PAPER_EXPERIMENT_H_
