#include "services/obstacle/ukf/paper_monte_carlo.h"

#include <algorithm>
#include <cmath>

namespace xhmap::ukf {
namespace {

// Two-sided 95 % quantile of the normal distribution.
constexpr double kZ95 = 1.959963984540054;

double Mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

}  // namespace

ConvergenceResult ConvergenceFromSquaredErrors(const std::vector<double>& sum_sq, int runs) {
  ConvergenceResult result;
  const double n = std::max(runs, 1);
  const std::size_t steps = sum_sq.size();
  result.rmse_z_m.resize(steps);
  double steady = 0.0;
  int steady_count = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    result.rmse_z_m[k] = std::sqrt(sum_sq[k] / n);
    if (k >= steps / 2) {
      steady += sum_sq[k] / n;
      ++steady_count;
    }
  }
  result.steady_rmse_z_m = steady_count > 0 ? std::sqrt(steady / steady_count) : 0.0;
  result.lag_steps = LagFromRmse(result.rmse_z_m, 2.0 * result.steady_rmse_z_m);
  return result;
}

double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const double at = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (at - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

FigureStatistics Summarize(std::vector<double> values) {
  FigureStatistics s;
  if (values.empty()) return s;
  s.mean = Mean(values);
  s.sd = SampleStandardDeviation(values);
  const double half_width = kZ95 * s.sd / std::sqrt(static_cast<double>(values.size()));
  s.mean_low = s.mean - half_width;
  s.mean_high = s.mean + half_width;
  std::sort(values.begin(), values.end());
  s.runs_low = Quantile(values, 0.025);
  s.runs_high = Quantile(values, 0.975);
  return s;
}

PaperTableRow RunPaperTableRow(const PaperExperimentOptions& o, std::uint64_t first_seed,
                               int runs) {
  PaperTableRow row;
  row.runs = std::max(runs, 0);
  row.first_seed = first_seed;
  const auto n = static_cast<std::size_t>(row.runs);
  std::vector<double> raw_z(n), ukf_z(n), ratio_z(n), raw_x(n), ukf_x(n), ratio_x(n);
  std::vector<double> sum_sq(static_cast<std::size_t>(std::max(o.steps, 0)), 0.0);
  for (std::size_t r = 0; r < n; ++r) {
    const PaperRun run = RunPaperExperiment(o, first_seed + r);
    raw_z[r] = SampleStandardDeviation(run.raw_z_m);
    ukf_z[r] = SampleStandardDeviation(run.filtered_z_m);
    ratio_z[r] = ukf_z[r] / raw_z[r];
    raw_x[r] = SampleStandardDeviation(run.raw_x_m);
    ukf_x[r] = SampleStandardDeviation(run.filtered_x_m);
    ratio_x[r] = ukf_x[r] / raw_x[r];
    row.refused_steps += run.refused_steps;
    for (std::size_t k = 0; k < sum_sq.size(); ++k) {
      const double e = run.filtered_z_m[k] - run.truth_z_m;
      sum_sq[k] += e * e;
    }
  }
  row.raw_std_z = Summarize(raw_z);
  row.ukf_std_z = Summarize(ukf_z);
  if (!ratio_z.empty()) row.first_ratio_z = ratio_z.front();
  row.ratio_z = Summarize(ratio_z);
  row.raw_std_x = Summarize(raw_x);
  row.ukf_std_x = Summarize(ukf_x);
  row.ratio_x = Summarize(ratio_x);
  row.convergence = ConvergenceFromSquaredErrors(sum_sq, row.runs);
  return row;
}

}  // namespace xhmap::ukf
