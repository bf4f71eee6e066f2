#include "services/common/grid/xh_map.h"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace xhmap::grid {
namespace {

constexpr double kPrecision = 1e-9;

XhMapOptions Options(int bands, double min_d, double max_d, double width) {
  XhMapOptions o;
  o.band_count = bands;
  o.min_disparity_px = min_d;
  o.max_disparity_px = max_d;
  o.bin_width_px = width;
  return o;
}

TEST(XhMapLayoutTest, PaperLayoutHasTwentyBandsOf32Columns) {
  const XhMapLayout l(Options(20, 4.0, 24.0, 1.0), 640);
  EXPECT_EQ(l.bands(), 20);
  EXPECT_EQ(l.bins(), 21);  // levels 4..24
  for (int b = 0; b < 20; ++b) {
    EXPECT_EQ(l.BandBegin(b), 32 * b);
    EXPECT_EQ(l.BandEnd(b), 32 * b + 32);
  }
  EXPECT_EQ(l.BandOf(31), 0);
  EXPECT_EQ(l.BandOf(32), 1);
  EXPECT_EQ(l.BandOf(639), 19);
  EXPECT_NEAR(l.BandCentre(0), 15.5, kPrecision);
}

TEST(XhMapLayoutTest, UnevenBandsCoverEveryColumnOnce) {
  const XhMapLayout l(Options(3, 4.0, 24.0, 1.0), 10);
  // Bands start at ceil(b * 10 / 3): 0, 4, 7.
  EXPECT_EQ(l.BandBegin(0), 0);
  EXPECT_EQ(l.BandBegin(1), 4);
  EXPECT_EQ(l.BandBegin(2), 7);
  EXPECT_EQ(l.BandEnd(2), 10);
  for (int u = 0; u < 10; ++u) {
    const int b = l.BandOf(u);
    EXPECT_GE(u, l.BandBegin(b));
    EXPECT_LT(u, l.BandEnd(b));
  }
}

TEST(XhMapLayoutTest, BinsAreCentredOnLevels) {
  const XhMapLayout l(Options(1, 4.0, 24.0, 1.0), 8);
  EXPECT_EQ(l.BinOf(4.0f), 0);
  EXPECT_EQ(l.BinOf(3.5f), 0);  // lower edge belongs to the bin
  EXPECT_EQ(l.BinOf(3.49f), -1);
  EXPECT_EQ(l.BinOf(4.49f), 0);
  EXPECT_EQ(l.BinOf(4.5f), 1);
  EXPECT_EQ(l.BinOf(24.0f), 20);
  EXPECT_EQ(l.BinOf(24.49f), 20);
  EXPECT_EQ(l.BinOf(24.5f), -1);  // upper edge is outside
  EXPECT_EQ(l.BinOf(0.0f), -1);
  EXPECT_EQ(l.BinOf(-5.0f), -1);
  EXPECT_EQ(l.BinOf(std::numeric_limits<float>::quiet_NaN()), -1);
  EXPECT_EQ(l.BinOf(std::numeric_limits<float>::infinity()), -1);
  EXPECT_NEAR(l.BinCentre(3), 7.0, kPrecision);
  EXPECT_NEAR(l.BinLowEdge(3), 6.5, kPrecision);
  EXPECT_NEAR(l.BinHighEdge(3), 7.5, kPrecision);
}

TEST(XhMapLayoutTest, WideBins) {
  const XhMapLayout l(Options(1, 10.0, 20.0, 2.5), 8);
  EXPECT_EQ(l.bins(), 5);
  EXPECT_EQ(l.BinOf(8.75f), 0);
  EXPECT_EQ(l.BinOf(11.24f), 0);
  EXPECT_EQ(l.BinOf(11.25f), 1);
  EXPECT_EQ(l.BinOf(21.24f), 4);
  EXPECT_EQ(l.BinOf(21.25f), -1);
}

TEST(XhMapLayoutTest, RefusesBadOptions) {
  EXPECT_THROW(XhMapLayout(Options(0, 4, 24, 1), 640), std::invalid_argument);
  EXPECT_THROW(XhMapLayout(Options(20, 0.4, 24, 1), 640), std::invalid_argument);  // edge <= 0
  EXPECT_THROW(XhMapLayout(Options(20, 4, 24.5, 1), 640), std::invalid_argument);  // not whole
  EXPECT_THROW(XhMapLayout(Options(20, 24, 4, 1), 640), std::invalid_argument);
  EXPECT_THROW(XhMapLayout(Options(20, 1, 300, 1), 640), std::invalid_argument);  // > 254 bins
  EXPECT_THROW(XhMapLayout(Options(20, 4, 24, 1), 10), std::invalid_argument);    // width < bands
}

TEST(XhMapTest, ResetZeroesEveryArray) {
  XhMap map;
  map.Reset(XhMapLayout(Options(4, 9.0, 11.0, 1.0), 64));
  ASSERT_EQ(map.counts.size(), 12u);
  map.counts[5] = 7;
  map.floor_counts[2] = 1;
  EXPECT_EQ(map.Count(1, 2), 7u);
  EXPECT_EQ(map.TotalCount(), 7u);
  map.Reset(map.layout);
  EXPECT_EQ(map.TotalCount(), 0u);
  EXPECT_EQ(map.floor_counts[2], 0u);
  EXPECT_EQ(map.disparity_sum.size(), 12u);
}

}  // namespace
}  // namespace xhmap::grid
