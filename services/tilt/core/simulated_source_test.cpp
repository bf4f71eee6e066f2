#include "services/tilt/core/simulated_source.h"
#include "services/common/geometry/angles.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace xhmap::tilt {
namespace {

constexpr double kPrecision = 1e-12;
using geometry::kPi;
constexpr double kDeg = kPi / 180.0;

TEST(SimulatedTiltSourceTest, SinusoidWithoutNoiseIsExact) {
  SimulatedSourceOptions o;
  o.roll = {1.0 * kDeg, 5.0 * kDeg, 0.25, 0.0};         // peak at t = 1 s
  o.pitch = {-2.0 * kDeg, 3.0 * kDeg, 0.5, kPi / 2.0};  // cosine
  SimulatedTiltSource source(o);
  const double t0 = 1000.0;  // time counts from the first call
  const auto first = source.Next(t0);
  ASSERT_TRUE(first.has_value());
  EXPECT_NEAR(first->stamp_s, t0, kPrecision);
  EXPECT_NEAR(first->roll_rad, 1.0 * kDeg, kPrecision);
  EXPECT_NEAR(first->pitch_rad, 1.0 * kDeg, kPrecision);  // -2 + 3 cos 0
  const auto peak = source.Next(t0 + 1.0);
  ASSERT_TRUE(peak.has_value());
  EXPECT_NEAR(peak->roll_rad, 6.0 * kDeg, kPrecision);
  EXPECT_NEAR(peak->pitch_rad, -5.0 * kDeg, kPrecision);  // -2 + 3 cos(pi)
  const geometry::RollPitch truth = source.TrueTilt(1.0);
  EXPECT_NEAR(truth.roll_rad, 6.0 * kDeg, kPrecision);
}

// A sample at t carries the angles and rates of t - lag, stamped t.
TEST(SimulatedTiltSourceTest, LagReportsAnEarlierMomentWithItsRate) {
  SimulatedSourceOptions o;
  o.roll = {0.0, 5.0 * kDeg, 2.0, 0.0};
  o.pitch = {0.1, 2.0 * kDeg, 1.0, 0.3};
  o.lag_s = 0.05;
  SimulatedTiltSource late(o);
  o.lag_s = 0.0;
  SimulatedTiltSource on_time(o);
  const double t0 = 50.0;
  late.Next(t0);
  on_time.Next(t0);
  for (const double t : {0.1, 0.33, 0.8}) {
    const auto s = late.Next(t0 + t);
    ASSERT_TRUE(s.has_value());
    EXPECT_NEAR(s->stamp_s, t0 + t, kPrecision);
    EXPECT_NEAR(s->roll_rad, on_time.TrueTilt(t - 0.05).roll_rad, kPrecision);
    EXPECT_NEAR(s->pitch_rad, on_time.TrueTilt(t - 0.05).pitch_rad, kPrecision);
    EXPECT_GT(std::abs(s->roll_rad - on_time.TrueTilt(t).roll_rad), 1e-3);
    ASSERT_TRUE(s->has_rates);
    // The rate is the angle's derivative: a central difference agrees.
    const double h = 1e-5;
    const double roll_rate =
        (on_time.TrueTilt(t - 0.05 + h).roll_rad - on_time.TrueTilt(t - 0.05 - h).roll_rad) /
        (2 * h);
    const double pitch_rate =
        (on_time.TrueTilt(t - 0.05 + h).pitch_rad - on_time.TrueTilt(t - 0.05 - h).pitch_rad) /
        (2 * h);
    EXPECT_NEAR(s->roll_rate_radps, roll_rate, 1e-6);
    EXPECT_NEAR(s->pitch_rate_radps, pitch_rate, 1e-6);
  }
}

TEST(SimulatedTiltSourceTest, AccelIsConsistentWithAngles) {
  SimulatedSourceOptions o;
  o.roll = {10.0 * kDeg, 20.0 * kDeg, 0.3, 0.1};
  o.pitch = {-5.0 * kDeg, 30.0 * kDeg, 0.2, 0.4};
  o.noise_std_rad = 1.0 * kDeg;
  SimulatedTiltSource source(o);
  for (int k = 0; k < 50; ++k) {
    const auto s = source.Next(0.1 * k);
    ASSERT_TRUE(s.has_value());
    ASSERT_TRUE(s->has_accel);
    EXPECT_NEAR(s->accel_mps2.norm(), kStandardGravity_mps2, 1e-9);
    geometry::RollPitch rp;
    ASSERT_EQ(RollPitchFromAccel(s->accel_mps2, &rp), SampleStatus::kOk);
    EXPECT_NEAR(rp.roll_rad, s->roll_rad, 1e-12);
    EXPECT_NEAR(rp.pitch_rad, s->pitch_rad, 1e-12);
    EXPECT_EQ(s->roll_var_rad2, 0.0);  // raw source: not estimated
  }
}

TEST(SimulatedTiltSourceTest, NoiseStatistics) {
  SimulatedSourceOptions o;
  o.roll.offset_rad = 3.0 * kDeg;
  o.pitch.offset_rad = -4.0 * kDeg;
  o.noise_std_rad = 0.5 * kDeg;
  o.seed = 11;
  SimulatedTiltSource source(o);
  constexpr int kCount = 20000;
  double roll_sum = 0, roll_sq = 0, pitch_sum = 0, pitch_sq = 0, cross = 0;
  for (int k = 0; k < kCount; ++k) {
    const auto s = source.Next(0.02 * k);
    const double dr = s->roll_rad - o.roll.offset_rad;
    const double dp = s->pitch_rad - o.pitch.offset_rad;
    roll_sum += dr;
    roll_sq += dr * dr;
    pitch_sum += dp;
    pitch_sq += dp * dp;
    cross += dr * dp;
  }
  const double sigma = o.noise_std_rad;
  // Mean within 4 standard errors, standard deviation within 3 %.
  const double mean_tol = 4.0 * sigma / std::sqrt(kCount);
  EXPECT_NEAR(roll_sum / kCount, 0.0, mean_tol);
  EXPECT_NEAR(pitch_sum / kCount, 0.0, mean_tol);
  EXPECT_NEAR(std::sqrt(roll_sq / kCount) / sigma, 1.0, 0.03);
  EXPECT_NEAR(std::sqrt(pitch_sq / kCount) / sigma, 1.0, 0.03);
  // Roll and pitch noise are independent.
  EXPECT_NEAR(cross / kCount / (sigma * sigma), 0.0, 0.05);
}

TEST(SimulatedTiltSourceTest, SameSeedSameSamples) {
  SimulatedSourceOptions o;
  o.roll = {0.0, 5.0 * kDeg, 0.1, 0.0};
  o.noise_std_rad = 0.2 * kDeg;
  o.seed = 5;
  SimulatedTiltSource a(o), b(o);
  o.seed = 6;
  SimulatedTiltSource c(o);
  int differences = 0;
  for (int k = 0; k < 100; ++k) {
    const double t = 0.02 * k;
    const auto sa = a.Next(t), sb = b.Next(t), sc = c.Next(t);
    EXPECT_EQ(sa->roll_rad, sb->roll_rad);
    EXPECT_EQ(sa->pitch_rad, sb->pitch_rad);
    EXPECT_EQ(sa->accel_mps2, sb->accel_mps2);
    if (sa->roll_rad != sc->roll_rad) ++differences;
  }
  EXPECT_EQ(differences, 100);
}

TEST(SimulatedTiltSourceTest, NoisePastVerticalIsFoldedBack) {
  SimulatedSourceOptions o;
  o.pitch.offset_rad = 89.0 * kDeg;
  o.noise_std_rad = 3.0 * kDeg;
  SimulatedTiltSource source(o);
  int folded = 0;
  for (int k = 0; k < 200; ++k) {
    const auto s = source.Next(0.01 * k);
    EXPECT_LE(std::abs(s->pitch_rad), kPi / 2.0);
    if (std::abs(s->roll_rad) > kPi / 2.0) ++folded;
  }
  EXPECT_GT(folded, 0);  // some samples crossed 90 deg and had roll turned
}

}  // namespace
}  // namespace xhmap::tilt
