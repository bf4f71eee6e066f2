#include "services/tilt/core/low_pass_filter.h"
#include "services/common/geometry/angles.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace xhmap::tilt {
namespace {

constexpr double kPrecision = 1e-12;
using geometry::kPi;

LowPassOptions WithCutoff(double cutoff_hz) {
  LowPassOptions o;
  o.cutoff_hz = cutoff_hz;
  o.min_std_rad = 0.0;
  return o;
}

TEST(AngleLowPassFilterTest, FirstSampleIsPassedThrough) {
  AngleLowPassFilter f(WithCutoff(2.0));
  EXPECT_FALSE(f.initialized());
  EXPECT_NEAR(f.Update(0.0, 0.3), 0.3, kPrecision);
  EXPECT_TRUE(f.initialized());
}

TEST(AngleLowPassFilterTest, StepResponseFollowsTimeConstant) {
  constexpr double kCutoffHz = 1.5;
  const double tau_s = 1.0 / (2.0 * kPi * kCutoffHz);
  AngleLowPassFilter f(WithCutoff(kCutoffHz));
  f.Update(0.0, 0.0);
  constexpr double kStep = 0.5;
  constexpr double kDt = 0.01;
  for (int k = 1; k <= 200; ++k) {
    const double t = k * kDt;
    const double y = f.Update(t, kStep);
    ASSERT_NEAR(y, kStep * (1.0 - std::exp(-t / tau_s)), kPrecision) << "t = " << t;
  }
  // One time constant after the step: 63.2 %.
  AngleLowPassFilter g(WithCutoff(kCutoffHz));
  g.Update(0.0, 0.0);
  EXPECT_NEAR(g.Update(tau_s, 1.0), 1.0 - std::exp(-1.0), kPrecision);
}

TEST(AngleLowPassFilterTest, UnevenSampleSpacingGivesSameCurve) {
  constexpr double kCutoffHz = 0.8;
  const double tau_s = 1.0 / (2.0 * kPi * kCutoffHz);
  AngleLowPassFilter f(WithCutoff(kCutoffHz));
  f.Update(10.0, 0.0);
  double t = 10.0;
  for (double dt : {0.001, 0.05, 0.013, 0.3, 0.02, 0.2, 0.0007}) {
    t += dt;
    EXPECT_NEAR(f.Update(t, 1.0), 1.0 - std::exp(-(t - 10.0) / tau_s), kPrecision);
  }
}

TEST(AngleLowPassFilterTest, ZeroCutoffPassesThrough) {
  AngleLowPassFilter f(WithCutoff(0.0));
  f.Update(0.0, 0.1);
  EXPECT_NEAR(f.Update(0.02, -0.4), -0.4, kPrecision);
  EXPECT_NEAR(f.Update(0.04, 0.7), 0.7, kPrecision);
}

TEST(AngleLowPassFilterTest, FollowsAngleAcrossPi) {
  // From +179 deg to -179 deg is 2 deg the short way, through 180.
  constexpr double kDeg = kPi / 180.0;
  AngleLowPassFilter f(WithCutoff(1.0));
  f.Update(0.0, 179.0 * kDeg);
  const double tau_s = 1.0 / (2.0 * kPi);
  const double y = f.Update(tau_s, -179.0 * kDeg);
  const double expected = 179.0 * kDeg + 2.0 * kDeg * (1.0 - std::exp(-1.0));  // past 180
  EXPECT_NEAR(y, expected - 2.0 * kPi, kPrecision);
  EXPECT_LT(y, -179.0 * kDeg);  // in (-pi, -179 deg): went the short way
}

TEST(AngleLowPassFilterTest, StampNotAdvancingRestarts) {
  AngleLowPassFilter f(WithCutoff(1.0));
  f.Update(1.0, 0.0);
  f.Update(1.1, 1.0);
  EXPECT_NEAR(f.Update(1.1, 0.25), 0.25, kPrecision);  // same stamp
  EXPECT_NEAR(f.Update(0.5, -0.3), -0.3, kPrecision);  // time went back
}

TEST(AngleLowPassFilterTest, VarianceStartsAtInitialAndHasFloor) {
  LowPassOptions o = WithCutoff(2.0);
  o.initial_std_rad = 0.1;
  o.min_std_rad = 0.02;
  AngleLowPassFilter f(o);
  f.Update(0.0, 0.0);
  EXPECT_NEAR(f.variance_rad2(), 0.01, kPrecision);
  // A perfectly constant input drives the estimate down to the floor.
  for (int k = 1; k < 5000; ++k) f.Update(k * 0.02, 0.0);
  EXPECT_NEAR(f.variance_rad2(), 0.02 * 0.02, kPrecision);
  EXPECT_NEAR(f.noise_variance_rad2(), 0.02 * 0.02, kPrecision);
}

TEST(AngleLowPassFilterTest, VarianceMatchesWhiteNoiseTheory) {
  // White noise of std s through y += a (x - y) has output variance
  // a s^2 / (2 - a); the filter should both report and achieve that.
  constexpr double kNoiseStd = 0.01;
  constexpr double kDt = 0.02;
  constexpr double kCutoffHz = 2.0;
  LowPassOptions o = WithCutoff(kCutoffHz);
  o.initial_std_rad = 0.05;
  AngleLowPassFilter f(o);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, kNoiseStd);
  constexpr double kTruth = 0.2;
  std::vector<double> outputs;
  double reported_sum = 0.0;
  constexpr int kWarmup = 1000, kCount = 50000;
  for (int k = 0; k < kWarmup + kCount; ++k) {
    const double y = f.Update(k * kDt, kTruth + noise(rng));
    if (k >= kWarmup) {
      outputs.push_back(y);
      reported_sum += f.variance_rad2();
    }
  }
  const double alpha = 1.0 - std::exp(-kDt * 2.0 * kPi * kCutoffHz);
  const double theory = alpha * kNoiseStd * kNoiseStd / (2.0 - alpha);
  double empirical = 0.0;
  for (double y : outputs) empirical += (y - kTruth) * (y - kTruth);
  empirical /= outputs.size();
  EXPECT_NEAR(empirical / theory, 1.0, 0.05);
  EXPECT_NEAR(reported_sum / kCount / theory, 1.0, 0.05);
  EXPECT_NEAR(f.noise_variance_rad2() / (kNoiseStd * kNoiseStd), 1.0, 0.3);
  // And the filter really smooths: 2 Hz at 50 Hz keeps about 12.5 % of the
  // input variance.
  EXPECT_NEAR(theory / (kNoiseStd * kNoiseStd), 0.125, 0.001);
}

TEST(AngleLowPassFilterTest, ResetForgets) {
  LowPassOptions o = WithCutoff(2.0);
  o.initial_std_rad = 0.1;
  AngleLowPassFilter f(o);
  f.Update(0.0, 0.0);
  for (int k = 1; k < 100; ++k) f.Update(k * 0.02, (k % 2) ? 0.5 : -0.5);
  f.Reset();
  EXPECT_FALSE(f.initialized());
  EXPECT_NEAR(f.Update(5.0, 0.7), 0.7, kPrecision);
  EXPECT_NEAR(f.variance_rad2(), 0.01, kPrecision);
}

}  // namespace
}  // namespace xhmap::tilt
