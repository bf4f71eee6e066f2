#include "services/obstacle/tilt_history.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>

#include <gtest/gtest.h>

namespace xhmap::obstacle {
namespace {

geometry::RollPitch Roll(double r) { return geometry::RollPitch{r, 0.0}; }

// A history of roll = stamp / 10 added at 'stamps' in that order.
TiltHistory RollTenthsAt(std::initializer_list<double> stamps) {
  TiltHistory h;
  for (const double stamp : stamps) h.Add(stamp, Roll(stamp / 10.0));
  return h;
}

TEST(TiltHistoryTest, PairsWithNewestNotAfter) {
  const TiltHistory h = RollTenthsAt({1.0, 2.0, 3.0});
  geometry::RollPitch t;
  double stamp = 0;
  ASSERT_TRUE(h.At(2.5, t, stamp));
  EXPECT_EQ(stamp, 2.0);
  EXPECT_EQ(t.roll_rad, 0.2);
  ASSERT_TRUE(h.At(3.0, t, stamp));
  EXPECT_EQ(t.roll_rad, 0.3);  // equal time counts as not after
  EXPECT_FALSE(h.At(0.5, t, stamp));
}

TEST(TiltHistoryTest, OutOfOrderSamplesAreSorted) {
  const TiltHistory h = RollTenthsAt({1.0, 3.0, 2.0});
  geometry::RollPitch t;
  double stamp = 0;
  ASSERT_TRUE(h.At(2.9, t, stamp));
  EXPECT_EQ(t.roll_rad, 0.2);
}

TEST(TiltHistoryTest, KeepsTheNewestWhenFull) {
  TiltHistory h;
  for (std::size_t i = 0; i < TiltHistory::kCapacity + 10; ++i) {
    h.Add(static_cast<double>(i), Roll(static_cast<double>(i)));
  }
  EXPECT_EQ(h.size(), TiltHistory::kCapacity);
  geometry::RollPitch t;
  double stamp = 0;
  EXPECT_FALSE(h.At(5.0, t, stamp));  // dropped
  ASSERT_TRUE(h.At(1e9, t, stamp));
  EXPECT_EQ(stamp, static_cast<double>(TiltHistory::kCapacity + 9));
}

// One sample (0.05, 0.1) at 10 s, a 0.5 s timeout and the fallback (0, 0.2):
// live up to the timeout, the fallback past it, the age either way.
TEST(PairTiltTest, LiveUpToTheTimeoutThenTheFallbackAndItsAge) {
  struct Case {
    double frame_s;
    bool live;
    double roll_rad;
    double pitch_rad;
    double age_s;
  };
  const Case cases[] = {{10.3, true, 0.05, 0.1, 0.3},
                        {10.5, true, 0.05, 0.1, 0.5},  // at the timeout: still live
                        {10.501, false, 0.0, 0.2, 0.501},
                        {10.8, false, 0.0, 0.2, 0.8}};
  TiltHistory h;
  h.Add(10.0, geometry::RollPitch{0.05, 0.1});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.frame_s);
    const TiltPairing p = PairTilt(h, c.frame_s, 0.5, geometry::RollPitch{0.0, 0.2});
    EXPECT_EQ(p.live, c.live);
    EXPECT_EQ(p.tilt.roll_rad, c.roll_rad);
    EXPECT_EQ(p.tilt.pitch_rad, c.pitch_rad);
    EXPECT_NEAR(p.age_s, c.age_s, 1e-9);
  }
}

TEST(PairTiltTest, NoSampleAtOrBeforeTheFrame) {
  TiltHistory h;
  const TiltPairing empty = PairTilt(h, 10.0, 0.5, geometry::RollPitch{0.01, 0.02});
  EXPECT_FALSE(empty.live);
  EXPECT_EQ(empty.age_s, -1.0);
  EXPECT_EQ(empty.tilt.roll_rad, 0.01);
  h.Add(11.0, geometry::RollPitch{0.05, 0.1});  // only a sample after the frame
  const TiltPairing later = PairTilt(h, 10.0, 0.5, geometry::RollPitch{0.01, 0.02});
  EXPECT_FALSE(later.live);
  EXPECT_EQ(later.age_s, -1.0);
  EXPECT_EQ(later.tilt.pitch_rad, 0.02);
}

TiltHistory::Entry WithRate(double stamp_s, double roll_rad, double rate_radps) {
  TiltHistory::Entry e;
  e.stamp_s = stamp_s;
  e.tilt = Roll(roll_rad);
  e.has_roll_rate = true;
  e.roll_rate_radps = rate_radps;
  return e;
}

// roll + rate * (age + latency) with a rate; the roll as it is without one.
TEST(PairTiltTest, TheRollRatePredictsTheRollAtTheFrameTime) {
  TiltHistory h;
  h.Add(WithRate(1.0, 0.1, 0.5));
  const TiltPairing now = PairTilt(h, 1.02, 0.5, Roll(0.0));
  EXPECT_TRUE(now.predicted);
  EXPECT_NEAR(now.tilt.roll_rad, 0.1 + 0.5 * 0.02, 1e-12);
  const TiltPairing late = PairTilt(h, 1.02, 0.5, Roll(0.0), 0.05);
  EXPECT_NEAR(late.tilt.roll_rad, 0.1 + 0.5 * 0.07, 1e-12);
  // A stale sample predicts nothing: the fallback.
  const TiltPairing stale = PairTilt(h, 2.0, 0.5, Roll(0.3), 0.05);
  EXPECT_FALSE(stale.predicted);
  EXPECT_DOUBLE_EQ(stale.tilt.roll_rad, 0.3);
  TiltHistory no_rate;
  no_rate.Add(1.0, Roll(0.1));
  const TiltPairing plain = PairTilt(no_rate, 1.02, 0.5, Roll(0.0), 0.05);
  EXPECT_FALSE(plain.predicted);
  EXPECT_DOUBLE_EQ(plain.tilt.roll_rad, 0.1);
}

// An IMU 50 ms late on a +-5 deg 2 Hz roll, sampled at 100 Hz: with its
// latency known the predicted roll is far nearer the truth than the
// sample's.
TEST(PairTiltTest, AKnownLatencyTakesMostOfTheLagAway) {
  constexpr double kTwoPi = 6.28318530717958647692;
  constexpr double kDegree = 3.14159265358979 / 180.0;
  const double a = 5.0 * kDegree, w = kTwoPi * 2.0, lag = 0.05;
  TiltHistory h;
  for (int i = 0; i < 200; ++i) {
    const double s = 0.01 * i;
    h.Add(WithRate(s, a * std::sin(w * (s - lag)), a * w * std::cos(w * (s - lag))));
  }
  double worst_plain = 0.0, worst_predicted = 0.0, worst_no_latency = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double t = 1.0 + 0.0137 * k;
    const double truth = a * std::sin(w * t);
    TiltHistory::Entry e;
    ASSERT_TRUE(h.At(t, e));
    worst_plain = std::max(worst_plain, std::abs(e.tilt.roll_rad - truth));
    worst_no_latency =
        std::max(worst_no_latency, std::abs(PairTilt(h, t, 0.5, Roll(0.0)).tilt.roll_rad - truth));
    worst_predicted = std::max(worst_predicted,
                               std::abs(PairTilt(h, t, 0.5, Roll(0.0), lag).tilt.roll_rad - truth));
  }
  EXPECT_GT(worst_plain, 2.5 * kDegree);
  EXPECT_LT(worst_no_latency, worst_plain);
  EXPECT_LT(worst_predicted, 0.5 * worst_plain);
  std::printf(
      "IMU 50 ms late, +-5 deg 2 Hz: worst roll error %.2f deg as sampled, %.2f deg "
      "predicted to the frame time, %.2f deg with latency_s = 0.05\n",
      worst_plain / kDegree, worst_no_latency / kDegree, worst_predicted / kDegree);
}

}  // namespace
}  // namespace xhmap::obstacle
