#include "services/obstacle/tilt_history.h"

#include <gtest/gtest.h>

namespace xhmap::obstacle {
namespace {

xh::Tilt Roll(double r) { return xh::Tilt{r, 0.0}; }

TEST(TiltHistoryTest, PairsWithNewestNotAfter) {
  TiltHistory h;
  h.Add(1.0, Roll(0.1));
  h.Add(2.0, Roll(0.2));
  h.Add(3.0, Roll(0.3));
  xh::Tilt t;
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
  xh::Tilt t;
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
  xh::Tilt t;
  double stamp = 0;
  EXPECT_FALSE(h.At(5.0, t, stamp));  // dropped
  ASSERT_TRUE(h.At(1e9, t, stamp));
  EXPECT_EQ(stamp, static_cast<double>(TiltHistory::kCapacity + 9));
}

}  // namespace
}  // namespace xhmap::obstacle
