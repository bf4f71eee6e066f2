#include "services/obstacle/ukf/sigma_points.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "services/obstacle/ukf/sigma_schemes_testing.h"

namespace xhmap::ukf {
namespace {

constexpr double kPrecision = 1e-12;

// P = [4 2; 2 3] has the Cholesky factor L = [2 0; 1 sqrt(2)].
Eigen::Matrix2d TestCovariance() { return (Eigen::Matrix2d() << 4.0, 2.0, 2.0, 3.0).finished(); }
Eigen::Vector2d TestMean() { return Eigen::Vector2d(1.0, -1.0); }

Eigen::Matrix<double, 2, 5> PointsOf(const SigmaWeights<2>& w) {
  Eigen::Matrix<double, 2, 5> points;
  EXPECT_TRUE(ComputeSigmaPoints<2>(w, TestMean(), TestCovariance(), &points));
  return points;
}

void ExpectColumn(const Eigen::Matrix<double, 2, 5>& points, int i, double a, double b) {
  EXPECT_NEAR(points(0, i), a, kPrecision) << "column " << i;
  EXPECT_NEAR(points(1, i), b, kPrecision) << "column " << i;
}

TEST(SigmaPointsTest, SimonWeightsAndPointsByHand) {
  const auto w = ComputeSigmaWeights<2>({SigmaScheme::kSimon, 1.0, 2.0, 0.0});
  EXPECT_EQ(w.first, 1);
  EXPECT_EQ(w.count(), 4);
  EXPECT_NEAR(w.scale, 2.0, kPrecision);
  EXPECT_NEAR(w.mean[0], 0.0, kPrecision);
  for (int i = 1; i < 5; ++i) {
    EXPECT_NEAR(w.mean[i], 0.25, kPrecision);
    EXPECT_NEAR(w.covariance[i], 0.25, kPrecision);
  }
  // sqrt(2 P) = sqrt(2) L = [2 sqrt2, 0; sqrt2, 2].
  const auto p = PointsOf(w);
  const double r2 = std::sqrt(2.0);
  ExpectColumn(p, 1, 1.0 + 2.0 * r2, -1.0 + r2);
  ExpectColumn(p, 2, 1.0, 1.0);
  ExpectColumn(p, 3, 1.0 - 2.0 * r2, -1.0 - r2);
  ExpectColumn(p, 4, 1.0, -3.0);
}

TEST(SigmaPointsTest, JulierWeightsAndPointsByHand) {
  const auto w = ComputeSigmaWeights<2>({SigmaScheme::kJulier, 1.0, 2.0, 1.0});
  EXPECT_EQ(w.first, 0);
  EXPECT_EQ(w.count(), 5);
  EXPECT_NEAR(w.scale, 3.0, kPrecision);
  EXPECT_NEAR(w.mean[0], 1.0 / 3.0, kPrecision);
  EXPECT_NEAR(w.covariance[0], 1.0 / 3.0, kPrecision);
  for (int i = 1; i < 5; ++i) EXPECT_NEAR(w.mean[i], 1.0 / 6.0, kPrecision);
  // sqrt(3 P) = sqrt(3) L = [2 sqrt3, 0; sqrt3, sqrt6].
  const auto p = PointsOf(w);
  const double r3 = std::sqrt(3.0);
  const double r6 = std::sqrt(6.0);
  ExpectColumn(p, 0, 1.0, -1.0);
  ExpectColumn(p, 1, 1.0 + 2.0 * r3, -1.0 + r3);
  ExpectColumn(p, 2, 1.0, -1.0 + r6);
  ExpectColumn(p, 3, 1.0 - 2.0 * r3, -1.0 - r3);
  ExpectColumn(p, 4, 1.0, -1.0 - r6);
}

TEST(SigmaPointsTest, MerweWeightsAndPointsByHand) {
  // lambda = 0.25 * 3 - 2 = -1.25, n + lambda = 0.75.
  const auto w = ComputeSigmaWeights<2>({SigmaScheme::kMerwe, 0.5, 2.0, 1.0});
  EXPECT_EQ(w.first, 0);
  EXPECT_NEAR(w.scale, 0.75, kPrecision);
  EXPECT_NEAR(w.mean[0], -5.0 / 3.0, kPrecision);
  EXPECT_NEAR(w.covariance[0], -5.0 / 3.0 + 1.0 - 0.25 + 2.0, kPrecision);
  for (int i = 1; i < 5; ++i) {
    EXPECT_NEAR(w.mean[i], 2.0 / 3.0, kPrecision);
    EXPECT_NEAR(w.covariance[i], 2.0 / 3.0, kPrecision);
  }
  // sqrt(0.75 P) = sqrt(0.75) L = [sqrt3, 0; sqrt3 / 2, sqrt1.5].
  const auto p = PointsOf(w);
  const double r3 = std::sqrt(3.0);
  const double r15 = std::sqrt(1.5);
  ExpectColumn(p, 1, 1.0 + r3, -1.0 + 0.5 * r3);
  ExpectColumn(p, 2, 1.0, -1.0 + r15);
  ExpectColumn(p, 3, 1.0 - r3, -1.0 - 0.5 * r3);
  ExpectColumn(p, 4, 1.0, -1.0 - r15);
}

class SigmaPointsMomentsTest : public ::testing::TestWithParam<SigmaPointOptions> {};

// Every scheme reproduces the mean and covariance it was drawn from.
TEST_P(SigmaPointsMomentsTest, RecoversMeanAndCovariance) {
  const auto w = ComputeSigmaWeights<2>(GetParam());
  const auto p = PointsOf(w);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i = w.first; i < 5; ++i) mean += w.mean[i] * p.col(i);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (int i = w.first; i < 5; ++i) {
    cov += w.covariance[i] * (p.col(i) - mean) * (p.col(i) - mean).transpose();
  }
  // Large opposite weights (Merwe, small alpha) cancel: scale the tolerance
  // by the sum of their magnitudes.
  const double tolerance = 1e-14 * std::max(1.0, w.mean.cwiseAbs().sum());
  EXPECT_NEAR(w.mean.sum(), 1.0, tolerance);
  EXPECT_NEAR((mean - TestMean()).norm(), 0.0, 10.0 * tolerance);
  // Merwe's centre covariance weight carries 1 - alpha^2 + beta, which adds
  // nothing at the mean.
  EXPECT_NEAR((cov - TestCovariance()).norm(), 0.0, 100.0 * tolerance);
}

INSTANTIATE_TEST_SUITE_P(Schemes, SigmaPointsMomentsTest,
                         ::testing::ValuesIn(testing::TestSchemes()), testing::SchemeTestName);

TEST(SigmaPointsTest, RefusesNonPositiveDefiniteCovariance) {
  const auto w = ComputeSigmaWeights<2>({});
  Eigen::Matrix<double, 2, 5> points;
  EXPECT_FALSE(ComputeSigmaPoints<2>(w, TestMean(), Eigen::Matrix2d::Zero(), &points));
  EXPECT_FALSE(ComputeSigmaPoints<2>(
      w, TestMean(), (Eigen::Matrix2d() << 1.0, 2.0, 2.0, 1.0).finished(), &points));
  Eigen::Matrix2d nan_cov = TestCovariance();
  nan_cov(1, 1) = NAN;
  EXPECT_FALSE(ComputeSigmaPoints<2>(w, TestMean(), nan_cov, &points));
  EXPECT_FALSE(ComputeSigmaPoints<2>(w, Eigen::Vector2d(INFINITY, 0.0), TestCovariance(), &points));
}

TEST(SigmaPointsTest, RejectsUnusableOptions) {
  EXPECT_THROW(ComputeSigmaWeights<2>({SigmaScheme::kJulier, 1.0, 2.0, -2.0}),
               std::invalid_argument);
  EXPECT_THROW(ComputeSigmaWeights<2>({SigmaScheme::kMerwe, 0.0, 2.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(ComputeSigmaWeights<2>({SigmaScheme::kMerwe, 1.0, NAN, 0.0}), std::invalid_argument);
  EXPECT_EQ(CheckSigmaPointOptions({SigmaScheme::kJulier, 1.0, 2.0, -2.0}, 2),
            "julier needs n + kappa > 0, got n = 2, kappa = -2");
  // Simon's points use none of the parameters.
  EXPECT_NO_THROW(ComputeSigmaWeights<2>({SigmaScheme::kSimon, 0.0, 2.0, -5.0}));
}

}  // namespace
}  // namespace xhmap::ukf
