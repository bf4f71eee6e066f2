#include "services/obstacle/tilt_history.h"

#include <gtest/gtest.h>

namespace xhmap::obstacle {
namespace {

geometry::RollPitch Roll(double r) { return geometry::RollPitch{r, 0.0}; }

TEST(TiltHistoryTest, PairsWithNewestNotAfter) {
  TiltHistory h;
  h.Add(1.0, Roll(0.1));
  h.Add(2.0, Roll(0.2));
  h.Add(3.0, Roll(0.3));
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
  TiltHistory h;
  h.Add(1.0, Roll(0.1));
  h.Add(3.0, Roll(0.3));
  h.Add(2.0, Roll(0.2));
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

TEST(PairTiltTest, LiveWithinTheTimeout) {
  TiltHistory h;
  h.Add(10.0, geometry::RollPitch{0.05, 0.1});
  const TiltPairing p = PairTilt(h, 10.3, 0.5, geometry::RollPitch{0.0, 0.2});
  EXPECT_TRUE(p.live);
  EXPECT_EQ(p.tilt.roll_rad, 0.05);
  EXPECT_EQ(p.tilt.pitch_rad, 0.1);
  EXPECT_NEAR(p.age_s, 0.3, 1e-9);
}

TEST(PairTiltTest, StaleSampleGivesTheFallbackAndItsAge) {
  TiltHistory h;
  h.Add(10.0, geometry::RollPitch{0.05, 0.1});
  const TiltPairing p = PairTilt(h, 10.8, 0.5, geometry::RollPitch{0.0, 0.2});
  EXPECT_FALSE(p.live);
  EXPECT_EQ(p.tilt.roll_rad, 0.0);
  EXPECT_EQ(p.tilt.pitch_rad, 0.2);
  EXPECT_NEAR(p.age_s, 0.8, 1e-9);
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
