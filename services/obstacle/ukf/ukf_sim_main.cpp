// xhmap-ukf-sim: the paper's UKF experiment (section 2.5); see --help.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "services/common/program/guarded_main.h"
#include "services/obstacle/ukf/paper_experiment.h"
#include "services/obstacle/ukf/plot.h"

namespace {

using xhmap::ukf::NoiseModel;
using xhmap::ukf::PaperExperimentOptions;
using xhmap::ukf::PaperRun;

// Exit status for any error while running; see --help.
constexpr int kExitRunError = 1;

constexpr double kPaperRawStdZ = 0.040;
constexpr double kPaperFilteredStdZ = 0.0105;

struct SimArguments {
  PaperExperimentOptions experiment;
  std::uint64_t seed = 1;
  int runs = 200;
  std::string out_dir;
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

const char* kUsage = R"(Usage: xhmap-ukf-sim [--seed N] [--out DIR] [options]

Reproduces the UKF experiment of "Predictive vision from stereo video"
(section 2.5): a static point at d = 147.7 px, u = 17.5 px (ground truth
Z = 1.4418 m) measured with 10% noise and filtered by the constant-position
UKF [Z, X] with Simon's sigma points, for R = 0.01 and 0.1 and 100 and 500
steps. Prints the standard deviations of Z and X before and after
filtering and the lag to converge; with --out writes figures 2.1-2.4 as PNG
and the measurements as t,d,u CSV (input for xhmap-ukf-filter).

What the paper leaves open, and what is assumed here:
  f and B   only f B = d Z = 212.95 px m follows from the paper. B = 0.12 m
            (a Bumblebee-class baseline) gives f = 1774.6 px. Z depends on f B
            only; X = u Z / f = 0.0142 m (cx = 0: the paper's u = f X / Z has
            no principal point), so X is reported in absolute and relative
            terms. The paper's "X about 1" fits no plausible camera.
  R         the measurement noise variance of d and u [px^2], R = r I; the
            paper calls it process noise.
  Q         not given; Q = diag(2e-7, 2e-7) m^2 per step by default, the value
            for which R = 0.1 gives the paper's filtered/raw ratio of Z
            (0.0105 / 0.040); every other figure is then a prediction.
  10% noise of the true d and u: "gaussian" (default) has standard deviation
            10% of the value; "uniform" adds value * U(-5%, +5%), standard
            deviation 2.9%, which gives the paper's raw Z std of 0.040 m
            (Gaussian 10% gives about 0.16 m). The table shows both.
  start     x0 = the first measurement triangulated; P0 = diagonal of
            J Rn J^T for the simulated noise Rn. Every step, the first too, is
            one predict + update.
  lag       over --runs seeded runs: the first step from which the RMSE of the
            filtered Z stays within 2x its steady-state value (the RMS over
            the second half of the steps).

Options:
  --seed N            seed of the single run in the table and figures (1)
  --out DIR           write figure_2_1.png ... figure_2_4.png and a CSV there
                      (created if missing)
  --noise gaussian|uniform
                      noise of the figures (gaussian)
  --noise-fraction F  the "10%" (0.1)
  --baseline M        B [m] (0.12); f follows from f B = d Z
  --cx PX             principal point column [px] (0)
  --q-z V, --q-x V    Q diagonal [m^2] (2e-7, 2e-7)
  --runs N            runs for the lag (200)
  --scheme simon|julier|merwe, --alpha A, --beta B, --kappa K
                      sigma points (simon)

Exit status: 0 done; 1 an error while running (a figure or the CSV cannot be
written, out of memory, ...; the message says which); 2 bad arguments.
)";

double Number(const std::string& option, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
    throw UsageError(option + ": expected a finite number, got '" + text + "'");
  }
  return v;
}

long Integer(const std::string& option, const std::string& text, long min) {
  const double v = Number(option, text);
  if (v != std::floor(v) || v < static_cast<double>(min) || v > 1e15) {
    throw UsageError(option + ": expected an integer >= " + std::to_string(min) + ", got '" + text +
                     "'");
  }
  return static_cast<long>(v);
}

// Returns false for --help.
bool Parse(int argc, char** argv, SimArguments* a) {
  auto& e = a->experiment;
  for (int i = 1; i < argc; ++i) {
    const std::string option = argv[i];
    if (option == "-h" || option == "--help") return false;
    if (option.rfind("--", 0) != 0) throw UsageError(option + ": unexpected argument");
    if (i + 1 >= argc) throw UsageError(option + ": missing value");
    const std::string value = argv[++i];
    if (option == "--seed") {
      a->seed = static_cast<std::uint64_t>(Integer(option, value, 0));
    } else if (option == "--out") {
      a->out_dir = value;
    } else if (option == "--noise") {
      if (value == "gaussian") {
        e.noise = NoiseModel::kGaussian;
      } else if (value == "uniform") {
        e.noise = NoiseModel::kUniform;
      } else {
        throw UsageError(option + ": expected gaussian or uniform, got '" + value + "'");
      }
    } else if (option == "--noise-fraction") {
      e.noise_fraction = Number(option, value);
      if (!(e.noise_fraction > 0.0 && e.noise_fraction < 1.0)) {
        throw UsageError(option + ": expected a value in (0, 1), got '" + value + "'");
      }
    } else if (option == "--baseline") {
      e.baseline_m = Number(option, value);
      if (!(e.baseline_m > 0.0)) throw UsageError(option + ": must be > 0");
    } else if (option == "--cx") {
      e.cx_px = Number(option, value);
    } else if (option == "--q-z") {
      e.q_z_m2 = Number(option, value);
      if (e.q_z_m2 < 0.0) throw UsageError(option + ": must be >= 0");
    } else if (option == "--q-x") {
      e.q_x_m2 = Number(option, value);
      if (e.q_x_m2 < 0.0) throw UsageError(option + ": must be >= 0");
    } else if (option == "--runs") {
      a->runs = static_cast<int>(Integer(option, value, 1));
      if (a->runs > 100000) throw UsageError(option + ": at most 100000");
    } else if (option == "--scheme") {
      using xhmap::ukf::SigmaScheme;
      if (value == "simon") {
        e.sigma_points.scheme = SigmaScheme::kSimon;
      } else if (value == "julier") {
        e.sigma_points.scheme = SigmaScheme::kJulier;
      } else if (value == "merwe") {
        e.sigma_points.scheme = SigmaScheme::kMerwe;
      } else {
        throw UsageError(option + ": expected simon, julier or merwe, got '" + value + "'");
      }
    } else if (option == "--alpha") {
      e.sigma_points.alpha = Number(option, value);
    } else if (option == "--beta") {
      e.sigma_points.beta = Number(option, value);
    } else if (option == "--kappa") {
      e.sigma_points.kappa = Number(option, value);
    } else {
      throw UsageError(option + ": unknown option");
    }
  }
  const std::string problem = xhmap::ukf::CheckSigmaPointOptions(e.sigma_points, 2);
  if (!problem.empty()) throw UsageError("--scheme: " + problem);
  return true;
}

std::vector<double> StepAxis(int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) x[i] = i + 1;
  return x;
}

std::string Fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

void WriteFigure(const std::string& path, const std::string& title, const std::string& axis,
                 const std::vector<double>& raw, const std::vector<double>& filtered, double truth,
                 bool dots) {
  using xhmap::ukf::PlotSeries;
  using xhmap::ukf::SeriesStyle;
  const std::vector<double> steps = StepAxis(static_cast<int>(raw.size()));
  std::vector<PlotSeries> series;
  series.push_back({"unfiltered (triangulated)", steps, raw, cv::Scalar(200, 120, 40),
                    dots ? SeriesStyle::kDots : SeriesStyle::kLine, dots ? 2 : 1});
  series.push_back({"UKF", steps, filtered, cv::Scalar(30, 30, 220), SeriesStyle::kLine, 2});
  series.push_back({"ground truth " + axis + " = " + Fixed(truth, 4) + " m",
                    {steps.front(), steps.back()},
                    {truth, truth},
                    cv::Scalar(40, 150, 40),
                    SeriesStyle::kLine,
                    2});
  xhmap::ukf::PlotOptions options;
  options.title = title;
  options.x_label = "time step";
  options.y_label = axis + " [m]";
  const cv::Mat img = xhmap::ukf::DrawPlot(options, series);
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write " + path);
  std::cout << "wrote " << path << '\n';
}

void WriteMeasurements(const std::string& path, const PaperRun& run) {
  std::ofstream out(path);
  out << "t,d,u\n";
  char buffer[96];
  for (std::size_t k = 0; k < run.d_px.size(); ++k) {
    std::snprintf(buffer, sizeof buffer, "%zu,%.17g,%.17g\n", k, run.d_px[k], run.u_px[k]);
    out << buffer;
  }
  if (!out) throw std::runtime_error("cannot write " + path);
  std::cout << "wrote " << path << '\n';
}

int Run(const SimArguments& a) {
  const auto camera = xhmap::ukf::PaperCamera(a.experiment);
  const double truth_x = xhmap::ukf::PaperTruthLateral(a.experiment);
  std::printf("Paper section 2.5: static point, constant-position UKF [Z, X], %s sigma points\n",
              xhmap::ukf::ToString(a.experiment.sigma_points.scheme));
  std::printf(
      "truth d = %.1f px, u = %.1f px, Z = %.4f m, X = %.5f m; f B = %.3f px m, "
      "B = %.3f m, f = %.1f px, cx = %.1f px\n",
      a.experiment.disparity_px, a.experiment.column_px, a.experiment.depth_m, truth_x,
      camera.focal_px * camera.baseline_m, camera.baseline_m, camera.focal_px, camera.cx_px);
  std::printf(
      "R = r I [px^2] (measurement noise), Q = diag(%g, %g) m^2 per step, %g%% noise, "
      "seed %llu, lag over %d runs\n",
      a.experiment.q_z_m2, a.experiment.q_x_m2, 100.0 * a.experiment.noise_fraction,
      static_cast<unsigned long long>(a.seed), a.runs);
  std::printf(
      "assumed (see --help): B (the paper gives neither f nor B); Q, fitted so that R = 0.1\n"
      "gives the paper's ratio 0.0105 / 0.040; noise 'gaussian' = sd %g%% of the value,\n"
      "'uniform' = value * U(-%g%%, +%g%%), the reading that matches the paper's raw Z sd;\n"
      "lag = first step from which the RMSE of Z over the runs stays within 2x its\n"
      "steady-state value (second half)\n\n",
      100.0 * a.experiment.noise_fraction, 50.0 * a.experiment.noise_fraction,
      50.0 * a.experiment.noise_fraction);
  std::printf("%-9s %6s %5s | %9s %9s %6s | %9s %9s %6s %7s | %5s\n", "noise", "R", "steps",
              "std Z raw", "std Z ukf", "ratio", "std X raw", "std X ukf", "ratio", "X ukf%",
              "lag");
  for (NoiseModel noise : {NoiseModel::kGaussian, NoiseModel::kUniform}) {
    for (double r : {0.01, 0.1}) {
      for (int steps : {100, 500}) {
        PaperExperimentOptions o = a.experiment;
        o.noise = noise;
        o.r_px2 = r;
        o.steps = steps;
        const PaperRun run = xhmap::ukf::RunPaperExperiment(o, a.seed);
        const auto lag = xhmap::ukf::MeasureConvergence(o, a.seed, a.runs);
        const double zr = xhmap::ukf::SampleStandardDeviation(run.raw_z_m);
        const double zf = xhmap::ukf::SampleStandardDeviation(run.filtered_z_m);
        const double xr = xhmap::ukf::SampleStandardDeviation(run.raw_x_m);
        const double xf = xhmap::ukf::SampleStandardDeviation(run.filtered_x_m);
        std::printf("%-9s %6.2f %5d | %9.4f %9.4f %6.3f | %9.6f %9.6f %6.3f %6.2f%% | %5d%s\n",
                    xhmap::ukf::ToString(noise), r, steps, zr, zf, zf / zr, xr, xf, xf / xr,
                    100.0 * xf / std::abs(run.truth_x_m), lag.lag_steps,
                    run.refused_steps > 0 ? "  (steps refused!)" : "");
      }
    }
  }
  std::printf("%-9s %6.2f %5d | %9.4f %9.4f %6.3f | %9s %9s %6s %7s | %5s\n", "paper", 0.1, 100,
              kPaperRawStdZ, kPaperFilteredStdZ, kPaperFilteredStdZ / kPaperRawStdZ, "n/a", "n/a",
              "~1", "", "n/a");
  std::printf("(X ukf%%: filtered X std relative to X; lag in steps)\n");

  if (a.out_dir.empty()) {
    std::printf("\nno --out DIR: figures not written\n");
    return 0;
  }
  std::printf("\nfigures (%s noise, seed %llu):\n", xhmap::ukf::ToString(a.experiment.noise),
              static_cast<unsigned long long>(a.seed));
  std::error_code error;
  std::filesystem::create_directories(a.out_dir, error);
  if (error) throw std::runtime_error("cannot create " + a.out_dir + ": " + error.message());
  const std::string dir = a.out_dir + "/";
  PaperExperimentOptions o = a.experiment;
  o.steps = 100;
  o.r_px2 = 0.01;
  const PaperRun r001 = xhmap::ukf::RunPaperExperiment(o, a.seed);
  WriteFigure(dir + "figure_2_1.png", "Figure 2.1: Z, R = 0.01, 100 steps", "Z", r001.raw_z_m,
              r001.filtered_z_m, r001.truth_z_m, false);
  o.r_px2 = 0.1;
  const PaperRun r01 = xhmap::ukf::RunPaperExperiment(o, a.seed);
  WriteFigure(dir + "figure_2_2.png", "Figure 2.2: Z, R = 0.1, 100 steps", "Z", r01.raw_z_m,
              r01.filtered_z_m, r01.truth_z_m, false);
  o.steps = 500;
  const PaperRun r500 = xhmap::ukf::RunPaperExperiment(o, a.seed);
  WriteFigure(dir + "figure_2_3.png", "Figure 2.3: Z, R = 0.1, 500 steps", "Z", r500.raw_z_m,
              r500.filtered_z_m, r500.truth_z_m, true);
  WriteFigure(dir + "figure_2_4.png", "Figure 2.4: X, R = 0.1, 500 steps", "X", r500.raw_x_m,
              r500.filtered_x_m, r500.truth_x_m, true);
  WriteMeasurements(dir + "measurements_r0.1_500.csv", r500);
  std::printf(
      "cross-check: xhmap-ukf-filter --focal %.17g --baseline %.17g --cx %.17g "
      "--q %.17g,%.17g --r 0.1,0.1 --p0 %.17g,%.17g < %smeasurements_r0.1_500.csv\n"
      "gives the filtered Z, X of figures 2.3 and 2.4 (last row: Z = %.17g, X = %.17g)\n",
      camera.focal_px, camera.baseline_m, camera.cx_px, o.q_z_m2, o.q_x_m2, r500.prior.P(0, 0),
      r500.prior.P(1, 1), dir.c_str(), r500.filtered_z_m.back(), r500.filtered_x_m.back());
  return 0;
}

int Main(int argc, char** argv) {
  SimArguments arguments;
  try {
    if (!Parse(argc, argv, &arguments)) {
      std::cout << kUsage;
      return 0;
    }
  } catch (const UsageError& e) {
    std::cerr << "xhmap-ukf-sim: " << e.what() << " (see --help)\n";
    return 2;
  }
  return Run(arguments);
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain("xhmap-ukf-sim", kExitRunError,
                                     [&] { return Main(argc, argv); });
}
