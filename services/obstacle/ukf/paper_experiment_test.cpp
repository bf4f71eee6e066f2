#include "services/obstacle/ukf/paper_experiment.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <gtest/gtest.h>

#include "services/obstacle/ukf/filter_csv.h"

namespace xhmap::ukf {
namespace {

constexpr double kPrecision = 1e-12;

TEST(PaperExperimentTest, CameraFollowsFromTruth) {
  const PaperExperimentOptions o;
  const geometry::StereoIntrinsics c = PaperCamera(o);
  EXPECT_NEAR(c.focal_px * c.baseline_m, 147.7 * 1.4418, kPrecision);
  EXPECT_NEAR(c.focal_px, 147.7 * 1.4418 / 0.12, kPrecision);
  EXPECT_NEAR(PaperTruthLateral(o), 17.5 * 1.4418 / c.focal_px, kPrecision);
  EXPECT_NEAR(RelativeNoiseStd(o), 0.1, kPrecision);
  PaperExperimentOptions u;
  u.noise = NoiseModel::kUniform;
  EXPECT_NEAR(RelativeNoiseStd(u), 0.1 / std::sqrt(12.0), kPrecision);
}

TEST(PaperExperimentTest, SeedsAreReproducible) {
  PaperExperimentOptions o;
  o.steps = 50;
  const PaperRun a = RunPaperExperiment(o, 5);
  const PaperRun b = RunPaperExperiment(o, 5);
  const PaperRun c = RunPaperExperiment(o, 6);
  EXPECT_EQ(a.d_px, b.d_px);
  EXPECT_EQ(a.filtered_z_m, b.filtered_z_m);
  EXPECT_NE(a.d_px, c.d_px);
  EXPECT_EQ(a.refused_steps, 0);
  // The first raw point is the prior's state.
  EXPECT_NEAR(a.prior.x[0], a.raw_z_m[0], kPrecision);
  EXPECT_NEAR(a.prior.x[1], a.raw_x_m[0], kPrecision);
}

TEST(PaperExperimentTest, NoiseHasTheStatedSpread) {
  PaperExperimentOptions o;
  o.steps = 20000;
  const PaperRun g = RunPaperExperiment(o, 1);
  std::vector<double> rel(g.d_px.size());
  for (std::size_t i = 0; i < rel.size(); ++i) rel[i] = g.d_px[i] / o.disparity_px - 1.0;
  EXPECT_NEAR(SampleStandardDeviation(rel), 0.1, 0.003);
  o.noise = NoiseModel::kUniform;
  const PaperRun u = RunPaperExperiment(o, 1);
  double lo = 1.0;
  double hi = -1.0;
  for (std::size_t i = 0; i < rel.size(); ++i) {
    rel[i] = u.u_px[i] / o.column_px - 1.0;
    lo = std::min(lo, rel[i]);
    hi = std::max(hi, rel[i]);
  }
  EXPECT_NEAR(SampleStandardDeviation(rel), 0.1 / std::sqrt(12.0), 0.001);
  EXPECT_GE(lo, -0.05);
  EXPECT_LE(hi, 0.05);
  EXPECT_LT(lo, -0.049);
  EXPECT_GT(hi, 0.049);
}

TEST(PaperExperimentTest, LargerRSmoothsMore) {
  PaperExperimentOptions o;
  o.steps = 500;
  o.r_px2 = 0.01;
  const PaperRun fast = RunPaperExperiment(o, 3);
  o.r_px2 = 0.1;
  const PaperRun slow = RunPaperExperiment(o, 3);
  EXPECT_EQ(fast.d_px, slow.d_px);
  const double raw = SampleStandardDeviation(slow.raw_z_m);
  EXPECT_LT(SampleStandardDeviation(slow.filtered_z_m), SampleStandardDeviation(fast.filtered_z_m));
  EXPECT_LT(SampleStandardDeviation(fast.filtered_z_m), raw);
}

TEST(PaperExperimentTest, StatisticsByHand) {
  EXPECT_NEAR(SampleStandardDeviation({1.0, 2.0, 3.0, 4.0}), std::sqrt(5.0 / 3.0), kPrecision);
  EXPECT_EQ(SampleStandardDeviation({2.0}), 0.0);
  EXPECT_EQ(LagFromRmse({5, 4, 3, 1, 2, 1, 1}, 2.0), 3);
  EXPECT_EQ(LagFromRmse({1, 1, 1}, 2.0), 0);
  EXPECT_EQ(LagFromRmse({1, 1, 3}, 2.0), 3);
  EXPECT_EQ(LagFromRmse({}, 2.0), 0);
}

// The experiment's filter and xhmap-ukf-filter fed its measurements with the
// same parameters give the same numbers.
TEST(PaperExperimentTest, FilterToolReproducesTheRun) {
  PaperExperimentOptions o;
  o.steps = 60;
  const PaperRun run = RunPaperExperiment(o, 11);
  std::ostringstream csv;
  char buffer[96];
  for (int k = 0; k < o.steps; ++k) {
    std::snprintf(buffer, sizeof buffer, "%d,%.17g,%.17g\n", k, run.d_px[k], run.u_px[k]);
    csv << buffer;
  }
  FilterCsvOptions f;
  f.camera = PaperCamera(o);
  f.q = {o.q_z_m2, o.q_x_m2};
  f.r = {o.r_px2, o.r_px2};
  f.p0 = {run.prior.P(0, 0), run.prior.P(1, 1)};
  std::istringstream in(csv.str());
  std::ostringstream out;
  std::ostringstream err;
  ASSERT_EQ(RunFilterCsv(f, in, out, err), 0);
  std::istringstream rows(out.str());
  std::string line;
  std::getline(rows, line);
  for (int k = 0; k < o.steps; ++k) {
    ASSERT_TRUE(std::getline(rows, line));
    double t = 0.0;
    double z = 0.0;
    double x = 0.0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &t, &z, &x), 3);
    EXPECT_EQ(z, run.filtered_z_m[k]) << k;
    EXPECT_EQ(x, run.filtered_x_m[k]) << k;
  }
}

}  // namespace
}  // namespace xhmap::ukf
