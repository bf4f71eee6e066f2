#include "services/obstacle/ukf/paper_monte_carlo.h"

#include <cmath>

#include <gtest/gtest.h>

namespace xhmap::ukf {
namespace {

constexpr double kPrecision = 1e-12;
// The paper's quoted ratio of filtered to raw Z spread (0.0105 / 0.040).
constexpr double kPaperRatio = 0.0105 / 0.040;

PaperExperimentOptions PaperCase(int steps) {
  PaperExperimentOptions o;
  o.noise = NoiseModel::kUniform;
  o.r_px2 = 0.1;
  o.steps = steps;
  return o;
}

TEST(PaperMonteCarloTest, StatisticsByHand) {
  const std::vector<double> sorted = {1.0, 2.0, 3.0, 4.0, 5.0};
  EXPECT_NEAR(Quantile(sorted, 0.0), 1.0, kPrecision);
  EXPECT_NEAR(Quantile(sorted, 1.0), 5.0, kPrecision);
  EXPECT_NEAR(Quantile(sorted, 0.5), 3.0, kPrecision);
  EXPECT_NEAR(Quantile(sorted, 0.1), 1.4, kPrecision);  // 0.1 * 4 = 0.4 past the first
  EXPECT_NEAR(Quantile(sorted, 0.975), 4.9, kPrecision);
  EXPECT_EQ(Quantile({}, 0.5), 0.0);
  const FigureStatistics s = Summarize({4.0, 1.0, 3.0, 2.0});  // unsorted on purpose
  EXPECT_NEAR(s.mean, 2.5, kPrecision);
  EXPECT_NEAR(s.sd, std::sqrt(5.0 / 3.0), kPrecision);
  const double half = 1.959963984540054 * std::sqrt(5.0 / 3.0) / 2.0;
  EXPECT_NEAR(s.mean_low, 2.5 - half, kPrecision);
  EXPECT_NEAR(s.mean_high, 2.5 + half, kPrecision);
  EXPECT_NEAR(s.runs_low, 1.075, kPrecision);
  EXPECT_NEAR(s.runs_high, 3.925, kPrecision);
  const FigureStatistics none = Summarize({});
  EXPECT_EQ(none.mean, 0.0);
  EXPECT_EQ(none.runs_high, 0.0);
}

// A row is its runs: the first seed alone is its first run, and the ratio's
// statistics are those of the per-run ratios.
TEST(PaperMonteCarloTest, RowIsTheRunsOfItsSeeds) {
  const PaperExperimentOptions o = PaperCase(60);
  const PaperTableRow row = RunPaperTableRow(o, 7, 3);
  std::vector<double> ratios;
  for (std::uint64_t seed = 7; seed < 10; ++seed) {
    const PaperRun run = RunPaperExperiment(o, seed);
    ratios.push_back(SampleStandardDeviation(run.filtered_z_m) /
                     SampleStandardDeviation(run.raw_z_m));
  }
  const FigureStatistics expected = Summarize(ratios);
  EXPECT_EQ(row.runs, 3);
  EXPECT_NEAR(row.first_ratio_z, ratios.front(), kPrecision);
  EXPECT_NEAR(row.ratio_z.mean, expected.mean, kPrecision);
  EXPECT_NEAR(row.ratio_z.sd, expected.sd, kPrecision);
  EXPECT_NEAR(row.ratio_z.runs_low, expected.runs_low, kPrecision);
  EXPECT_EQ(row.refused_steps, 0);
  ASSERT_EQ(row.convergence.rmse_z_m.size(), 60u);
}

// The interval of the mean is honest: two disjoint blocks of 200 seeds
// differ by less than their combined 95 % half-width.
TEST(PaperMonteCarloTest, DisjointSeedBlocksAgreeWithinTheirIntervals) {
  const PaperExperimentOptions o = PaperCase(100);
  const PaperTableRow a = RunPaperTableRow(o, 1, 200);
  const PaperTableRow b = RunPaperTableRow(o, 1001, 200);
  const double se_a = (a.ratio_z.mean_high - a.ratio_z.mean_low) / (2 * 1.959963984540054);
  const double se_b = (b.ratio_z.mean_high - b.ratio_z.mean_low) / (2 * 1.959963984540054);
  EXPECT_NEAR(se_a, a.ratio_z.sd / std::sqrt(200.0), kPrecision);
  EXPECT_LT(std::abs(a.ratio_z.mean - b.ratio_z.mean), 1.959963984540054 * std::hypot(se_a, se_b));
  // Single runs spread far wider than the mean's interval.
  EXPECT_GT(a.ratio_z.runs_high - a.ratio_z.runs_low,
            5.0 * (a.ratio_z.mean_high - a.ratio_z.mean_low));
}

// With the uniform reading of "10%" the raw Z spread is the paper's 0.040 m
// on average; the filtered/raw ratio over 200 seeds is 0.29 at 100 steps
// (the paper quotes 0.263, below the mean's interval but well inside the
// range of single runs) and 0.28 at 500.
TEST(PaperMonteCarloTest, TheTableOverSeedsAgainstThePaper) {
  const PaperTableRow hundred = RunPaperTableRow(PaperCase(100), 1, 200);
  EXPECT_NEAR(hundred.raw_std_z.mean, 0.040, 0.002);
  EXPECT_GT(hundred.ratio_z.mean, 0.28);
  EXPECT_LT(hundred.ratio_z.mean, 0.30);
  EXPECT_LT(hundred.ratio_z.mean_low, hundred.ratio_z.mean);
  EXPECT_GT(hundred.ratio_z.mean_high, hundred.ratio_z.mean);
  EXPECT_LT(kPaperRatio, hundred.ratio_z.mean_low);
  EXPECT_GT(kPaperRatio, hundred.ratio_z.runs_low);
  EXPECT_LT(kPaperRatio, hundred.ratio_z.runs_high);
  const PaperTableRow five_hundred = RunPaperTableRow(PaperCase(500), 1, 200);
  EXPECT_GT(five_hundred.ratio_z.mean, 0.265);
  EXPECT_LT(five_hundred.ratio_z.mean, 0.285);
  EXPECT_LT(five_hundred.ratio_z.mean, hundred.ratio_z.mean);
}

// Q = 0, the paper's point that does not move: the filter keeps averaging,
// so it smooths more than with the default Q and its error keeps falling
// with the steps.
TEST(PaperMonteCarloTest, WithoutProcessNoiseTheFilterKeepsAveraging) {
  PaperExperimentOptions o = PaperCase(500);
  const PaperTableRow with_q = RunPaperTableRow(o, 1, 100);
  o.q_z_m2 = o.q_x_m2 = 0.0;
  const PaperTableRow without_q = RunPaperTableRow(o, 1, 100);
  EXPECT_LT(without_q.ratio_z.mean, with_q.ratio_z.mean);
  EXPECT_LT(without_q.convergence.steady_rmse_z_m, with_q.convergence.steady_rmse_z_m);
  // From step 100 to 500 the error of an average of n falls by sqrt(5);
  // triangulation's bias (Z = f B / d is convex in d) keeps it from the
  // full factor. With Q the filter forgets, and its error stays level.
  const auto& rmse = without_q.convergence.rmse_z_m;
  EXPECT_LT(rmse[499], 0.6 * rmse[99]);
  const auto& forgetting = with_q.convergence.rmse_z_m;
  EXPECT_GT(forgetting[499], 0.8 * forgetting[99]);
  EXPECT_EQ(without_q.refused_steps, 0);
}

TEST(PaperMonteCarloTest, ConvergenceLagGrowsWithR) {
  PaperExperimentOptions o;
  o.steps = 200;
  o.r_px2 = 0.01;
  const ConvergenceResult fast = RunPaperTableRow(o, 2, 100).convergence;
  o.r_px2 = 0.1;
  const ConvergenceResult slow = RunPaperTableRow(o, 2, 100).convergence;
  ASSERT_EQ(fast.rmse_z_m.size(), 200u);
  EXPECT_LT(slow.steady_rmse_z_m, fast.steady_rmse_z_m);
  EXPECT_GE(slow.lag_steps, fast.lag_steps);
  EXPECT_LT(slow.lag_steps, 200);
  // The lag is where the RMSE curve stays below twice its steady value.
  const double band = 2.0 * slow.steady_rmse_z_m;
  for (int k = slow.lag_steps; k < 200; ++k) EXPECT_LE(slow.rmse_z_m[k], band);
  if (slow.lag_steps > 0) {
    EXPECT_GT(slow.rmse_z_m[slow.lag_steps - 1], band);
  }
}

}  // namespace
}  // namespace xhmap::ukf
