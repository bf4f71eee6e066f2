// xhmap-ukf-sim: the paper's UKF experiment (section 2.5); see --help.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "services/common/program/command_line.h"
#include "services/common/program/guarded_main.h"
#include "services/obstacle/ukf/filter_csv_command_line.h"
#include "services/obstacle/ukf/paper_experiment.h"
#include "services/obstacle/ukf/plot.h"

namespace {

using xhmap::ukf::NoiseModel;
using xhmap::ukf::PaperExperimentOptions;
using xhmap::ukf::PaperRun;

// Exit status for any error while running; see --help.
constexpr int kExitRunError = 1;

// Seeds stay exact as doubles, as they once were parsed.
constexpr long long kLargestSeed = 1000000000000000;

constexpr double kPaperRawStdZ = 0.040;
constexpr double kPaperFilteredStdZ = 0.0105;

struct SimArguments {
  PaperExperimentOptions experiment;
  std::uint64_t seed = 1;
  int runs = 200;
  std::string out_dir;
};

constexpr char kDescription[] =
    R"(Reproduces the UKF experiment of "Predictive vision from stereo video"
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
            the second half of the steps).)";

constexpr char kExitStatuses[] =
    R"(Exit status: 0 done; 1 an error while running (a figure or the CSV cannot be
written, out of memory, ...; the message says which); 2 bad arguments.)";

// Parses the command line into 'a'; returns the exit status when the
// program ends here (after --help or a bad command line).
std::optional<int> Parse(int argc, char** argv, SimArguments* a) {
  using xhmap::program::NonNegative;
  auto& e = a->experiment;
  CLI::App app(kDescription, "xhmap-ukf-sim");
  app.footer(kExitStatuses);
  app.add_option("--seed", a->seed, "seed of the single run in the table and figures")
      ->check(xhmap::program::IntegerIn(0, kLargestSeed))
      ->capture_default_str();
  app.add_option("--out", a->out_dir,
                 "write figure_2_1.png ... figure_2_4.png and a CSV there (created if missing)")
      ->type_name("DIR");
  xhmap::program::AddChoiceOption(
      app, "--noise", {{"gaussian", NoiseModel::kGaussian}, {"uniform", NoiseModel::kUniform}},
      &e.noise, "noise of the figures (default gaussian)");
  app.add_option("--noise-fraction", e.noise_fraction, "the \"10%\", in (0, 1)")
      ->check(xhmap::program::FiniteWhere([](double f) { return f > 0.0 && f < 1.0; },
                                          "a number in (0, 1)"))
      ->capture_default_str();
  app.add_option("--baseline", e.baseline_m, "B [m]; f follows from f B = d Z")
      ->check(xhmap::program::Positive())
      ->capture_default_str();
  app.add_option("--cx", e.cx_px, "principal point column [px]")
      ->check(xhmap::program::Finite())
      ->capture_default_str();
  app.add_option("--q-z", e.q_z_m2, "Q diagonal, Z [m^2]")
      ->check(NonNegative())
      ->capture_default_str();
  app.add_option("--q-x", e.q_x_m2, "Q diagonal, X [m^2]")
      ->check(NonNegative())
      ->capture_default_str();
  app.add_option("--runs", a->runs, "runs for the lag")
      ->check(xhmap::program::IntegerIn(1, 100000))
      ->capture_default_str();
  xhmap::ukf::AddSigmaPointOptions(app, &e.sigma_points);
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return status;
  const std::string problem = xhmap::ukf::CheckSigmaPointOptions(e.sigma_points, 2);
  if (!problem.empty()) {
    return xhmap::program::RefuseCommandLine(app, "--scheme: " + problem);
  }
  return std::nullopt;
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
  if (const auto status = Parse(argc, argv, &arguments)) return *status;
  return Run(arguments);
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain("xhmap-ukf-sim", kExitRunError,
                                     [&] { return Main(argc, argv); });
}
