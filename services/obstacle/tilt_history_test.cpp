#include "services/obstacle/tilt_history.h"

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

}  // namespace
}  // namespace xhmap::obstacle
