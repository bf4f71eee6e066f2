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
#include "services/obstacle/ukf/paper_monte_carlo.h"
#include "services/obstacle/ukf/plot.h"

namespace {

using xhmap::ukf::NoiseModel;
using xhmap::ukf::PaperExperimentOptions;
using xhmap::ukf::PaperRun;

// Exit status for any error while running; see --help.
constexpr int kExitRunError = 1;

// Seeds stay exact as doubles, as they once were parsed.
constexpr long long kLargestSeed = 1000000000000000;

// The paper's quoted figures (section 2.5): R = 0.1, 100 steps.
constexpr double kPaperRawStdZ = 0.040;
constexpr double kPaperFilteredStdZ = 0.0105;
constexpr double kPaperR = 0.1;
constexpr int kPaperSteps = 100;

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
steps, with the configured Q and with Q = 0. Over --runs seeds it prints the
standard deviations of Z and X before and after filtering (mean +- sd), the
95% interval of the mean ratio, the range of 95% of single runs, the first
seed alone, and the lag to converge; the paper's quoted figures stand beside
the row they correspond to. With --out writes figures 2.1-2.4 as PNG and the
measurements as t,d,u CSV (input for xhmap-ukf-filter).

What the paper leaves open, and what is assumed here:
  f and B   only f B = d Z = 212.95 px m follows from the paper. B = 0.12 m
            (a Bumblebee-class baseline) gives f = 1774.6 px. Z depends on f B
            only; X = u Z / f = 0.0142 m (cx = 0: the paper's u = f X / Z has
            no principal point), so X is reported in absolute and relative
            terms. The paper's "X about 1" fits no plausible camera.
  R         the measurement noise variance of d and u [px^2], R = r I; the
            paper calls it process noise.
  Q         not given; Q = diag(2e-7, 2e-7) m^2 per step by default, the value
            for which uniform noise, R = 0.1 and 100 steps gave seed 1 the
            paper's filtered/raw ratio of Z (0.0105 / 0.040). Over many seeds
            the mean ratio of that row is higher: the table says by how much.
            Q = 0 (the paper's point does not move) is in the table too.
  10% noise of the true d and u: "gaussian" (default) has standard deviation
            10% of the value; "uniform" adds value * U(-5%, +5%), standard
            deviation 2.9%, which gives the paper's raw Z std of 0.040 m
            (Gaussian 10% gives about 0.16 m). The table shows both.
  start     x0 = the first measurement triangulated; P0 = diagonal of
            J Rn J^T for the simulated noise Rn. Every step, the first too, is
            one predict + update.
  lag       over the runs: the first step from which the RMSE of the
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
  app.add_option("--seed", a->seed, "first seed of the runs, and the seed of the figures")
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
  app.add_option("--runs", a->runs, "runs (seeds --seed, --seed + 1, ...) behind every figure")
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

// "mean +- sd" of a figure.
std::string MeanSd(const xhmap::ukf::FigureStatistics& s, int decimals) {
  return Fixed(s.mean, decimals) + " +- " + Fixed(s.sd, decimals);
}

std::string Interval(double low, double high, int decimals) {
  return "[" + Fixed(low, decimals) + ", " + Fixed(high, decimals) + "]";
}

struct TableCase {
  NoiseModel noise;
  double r_px2;
  int steps;
  bool no_process_noise;  // Q = 0
};

// The rows: both noise readings, R = 0.01 and 0.1, 100 and 500 steps, with
// the configured Q; then Q = 0 for the same cases.
std::vector<TableCase> TableCases() {
  std::vector<TableCase> cases;
  for (bool zero_q : {false, true}) {
    for (NoiseModel noise : {NoiseModel::kGaussian, NoiseModel::kUniform}) {
      for (double r : {0.01, 0.1}) {
        for (int steps : {100, 500}) cases.push_back({noise, r, steps, zero_q});
      }
    }
  }
  return cases;
}

bool IsPaperCase(const TableCase& c) {
  return c.noise == NoiseModel::kUniform && c.r_px2 == kPaperR && c.steps == kPaperSteps &&
         !c.no_process_noise;
}

PaperExperimentOptions CaseOptions(const PaperExperimentOptions& base, const TableCase& c) {
  PaperExperimentOptions o = base;
  o.noise = c.noise;
  o.r_px2 = c.r_px2;
  o.steps = c.steps;
  if (c.no_process_noise) o.q_z_m2 = o.q_x_m2 = 0.0;
  return o;
}

void PrintAssumptions(const SimArguments& a) {
  const auto& e = a.experiment;
  const auto camera = xhmap::ukf::PaperCamera(e);
  std::printf("Paper section 2.5: static point, constant-position UKF [Z, X], %s sigma points\n",
              xhmap::ukf::ToString(e.sigma_points.scheme));
  std::printf("from the paper: d = %.1f px, u = %.1f px, Z = %.4f m, %g%% noise, R = 0.01, 0.1\n",
              e.disparity_px, e.column_px, e.depth_m, 100.0 * e.noise_fraction);
  std::printf(
      "assumed (see --help):\n"
      "  B = %.3f m (the paper gives neither f nor B), so f = d Z / B = %.1f px (f B = %.3f px m)\n"
      "  cx = %.1f px, so the true X = (u - cx) Z / f = %.5f m\n"
      "  Q = diag(%g, %g) m^2 per step%s\n"
      "  noise: 'gaussian' = sd %g%% of the value; 'uniform' = value * U(-%g%%, +%g%%), fitted:\n"
      "  the reading whose raw Z sd is the paper's 0.040 m\n"
      "  x0 = the first measurement triangulated, P0 = diag(J Rn J^T) of the simulated noise\n"
      "  lag = first step from which the RMSE of Z over the runs stays within 2x its\n"
      "  steady-state value (RMS over the second half)\n",
      camera.baseline_m, camera.focal_px, camera.focal_px * camera.baseline_m, camera.cx_px,
      xhmap::ukf::PaperTruthLateral(e), e.q_z_m2, e.q_x_m2,
      e.q_z_m2 == PaperExperimentOptions{}.q_z_m2 && e.q_x_m2 == PaperExperimentOptions{}.q_x_m2
          ? ", fitted: the value for which uniform noise,\n  R = 0.1, 100 steps gave seed 1 "
            "the paper's ratio 0.0105 / 0.040"
          : "",
      100.0 * e.noise_fraction, 50.0 * e.noise_fraction, 50.0 * e.noise_fraction);
  std::printf(
      "Every figure is over %d runs (seeds %llu to %llu): mean +- sd, the 95%% interval of the\n"
      "mean (mean -+ 1.96 sd / sqrt(runs)) and the 2.5..97.5%% range of single runs;\n"
      "\"seed %llu\" is that one run alone. Standard deviations over each run's steps [m];\n"
      "ratio = filtered / raw.\n\n",
      a.runs, static_cast<unsigned long long>(a.seed),
      static_cast<unsigned long long>(a.seed + a.runs - 1),
      static_cast<unsigned long long>(a.seed));
}

std::string CaseLabel(const TableCase& c) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%-8s %4.2f %7s %5d", xhmap::ukf::ToString(c.noise), c.r_px2,
                c.no_process_noise ? "0" : "Q", c.steps);
  return buffer;
}

void PrintPaperComparison(const xhmap::ukf::PaperTableRow& row) {
  const double paper = kPaperFilteredStdZ / kPaperRawStdZ;
  const auto& r = row.ratio_z;
  const auto where = [](double v, double lo, double hi) {
    return v < lo ? "below" : v > hi ? "above" : "inside";
  };
  std::printf(
      "  ^ paper (quoted), R = %.2f, %d steps: std Z raw %.4f, ukf %.4f, ratio %.3f: %s the\n"
      "    95%% interval of the mean of the row above, %s its range of single runs\n",
      kPaperR, kPaperSteps, kPaperRawStdZ, kPaperFilteredStdZ, paper,
      where(paper, r.mean_low, r.mean_high), where(paper, r.runs_low, r.runs_high));
}

int Run(const SimArguments& a) {
  PrintAssumptions(a);
  const std::vector<TableCase> cases = TableCases();
  std::vector<xhmap::ukf::PaperTableRow> rows;
  for (const TableCase& c : cases) {
    const PaperExperimentOptions o = CaseOptions(a.experiment, c);
    rows.push_back(xhmap::ukf::RunPaperTableRow(o, a.seed, a.runs));
  }
  std::printf(
      "Z (Q column: Q as above, or 0)\n%-8s %4s %7s %5s | %-17s %-17s | %-15s %-16s %-16s | %6s "
      "%4s\n",
      "noise", "R", "Q", "steps", "std Z raw", "std Z ukf", "ratio", "mean 95%", "runs 95%", "seed",
      "lag");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& row = rows[i];
    std::printf("%s | %-17s %-17s | %-15s %-16s %-16s | %6.3f %4d%s\n", CaseLabel(cases[i]).c_str(),
                MeanSd(row.raw_std_z, 4).c_str(), MeanSd(row.ukf_std_z, 4).c_str(),
                MeanSd(row.ratio_z, 3).c_str(),
                Interval(row.ratio_z.mean_low, row.ratio_z.mean_high, 3).c_str(),
                Interval(row.ratio_z.runs_low, row.ratio_z.runs_high, 3).c_str(), row.first_ratio_z,
                row.convergence.lag_steps, row.refused_steps > 0 ? "  (steps refused!)" : "");
    if (IsPaperCase(cases[i])) PrintPaperComparison(row);
  }
  std::printf(
      "\nX (the paper quotes no X figures; X ukf%% = mean std X ukf / |true X|)\n"
      "%-8s %4s %7s %5s | %-21s %-21s | %-15s %-16s | %6s\n",
      "noise", "R", "Q", "steps", "std X raw", "std X ukf", "ratio", "mean 95%", "X ukf%");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& row = rows[i];
    std::printf("%s | %-21s %-21s | %-15s %-16s | %5.2f%%\n", CaseLabel(cases[i]).c_str(),
                MeanSd(row.raw_std_x, 6).c_str(), MeanSd(row.ukf_std_x, 6).c_str(),
                MeanSd(row.ratio_x, 3).c_str(),
                Interval(row.ratio_x.mean_low, row.ratio_x.mean_high, 3).c_str(),
                100.0 * row.ukf_std_x.mean / std::abs(xhmap::ukf::PaperTruthLateral(a.experiment)));
  }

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
  const auto camera = xhmap::ukf::PaperCamera(a.experiment);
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
