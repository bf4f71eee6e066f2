#ifndef XHMAP_UKF_PAPER_MONTE_CARLO_H_
#define XHMAP_UKF_PAPER_MONTE_CARLO_H_

#include <cstdint>
#include <vector>

#include "services/obstacle/ukf/paper_experiment.h"

// The paper's experiment over many seeds: every figure of its table as a
// distribution, so a single favourable seed cannot stand for the method.
namespace xhmap::ukf {

// One figure over the runs.
struct FigureStatistics {
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (n - 1) over the runs
  // 95 % interval of the mean: mean -+ 1.96 sd / sqrt(n).
  double mean_low = 0.0;
  double mean_high = 0.0;
  // 2.5 % and 97.5 % quantiles of the runs (linear between order
  // statistics): where 95 % of single runs fall.
  double runs_low = 0.0;
  double runs_high = 0.0;
};

// The statistics of 'values' (empty: all zero).
FigureStatistics Summarize(std::vector<double> values);

// The 'q' quantile of sorted 'values', q in [0, 1], interpolated linearly
// between the order statistics (0 for no values).
double Quantile(const std::vector<double>& sorted, double q);

struct ConvergenceResult {
  std::vector<double> rmse_z_m;  // per step, over the runs
  double steady_rmse_z_m = 0.0;  // RMS of rmse_z over the second half
  int lag_steps = 0;             // LagFromRmse(rmse_z, 2 * steady_rmse_z)
};

// The lag of the filtered Z on its RMSE curve, from the per-step sums of
// squared errors over 'runs' runs: the ensemble curve averages out
// single-run excursions.
ConvergenceResult ConvergenceFromSquaredErrors(const std::vector<double>& sum_sq, int runs);

// One row of the table: per run, the standard deviations of the raw and
// filtered Z and X over the run's steps and their ratios (filtered / raw).
struct PaperTableRow {
  int runs = 0;
  std::uint64_t first_seed = 0;  // runs used seeds first_seed ... first_seed + runs - 1
  FigureStatistics raw_std_z, ukf_std_z, ratio_z;
  FigureStatistics raw_std_x, ukf_std_x, ratio_x;
  double first_ratio_z = 0.0;     // ratio_z of the run of first_seed alone
  int refused_steps = 0;          // over all runs
  ConvergenceResult convergence;  // the lag, from the same runs
};

// Runs the experiment 'runs' times with seeds first_seed, first_seed + 1, ...
PaperTableRow RunPaperTableRow(const PaperExperimentOptions& options, std::uint64_t first_seed,
                               int runs);

}  // namespace xhmap::ukf

#endif  // XHMAP_UKF_PAPER_MONTE_CARLO_H_
