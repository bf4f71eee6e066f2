#include "services/obstacle/xh/depth_fold.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace xhmap::xh {
namespace {

// One band, bins 9..24 px (1 px wide).
XhMap Map() {
  XhMapOptions o;
  o.band_count = 1;
  o.min_disparity_px = 9.0;
  o.max_disparity_px = 24.0;
  o.bin_width_px = 1.0;
  XhMap map;
  map.Reset(XhMapLayout(o, 32));
  return map;
}

void Put(XhMap& map, int bin, std::uint32_t count, double disparity) {
  const int i = map.layout.Index(0, bin);
  map.counts[i] = count;
  map.column_sum[i] = 10.0 * count;
  map.disparity_sum[i] = disparity * count;
}

TEST(DepthFoldTest, FoldsTheNoiseOfASurfaceIntoIt) {
  XhMap map = Map();
  Put(map, 5, 1000, 14.0);
  Put(map, 4, 130, 13.0);   // 13 % of the peak, one bin away
  Put(map, 7, 20, 16.0);    // two bins away
  Put(map, 12, 400, 21.0);  // another surface, seven bins away
  DepthFolder folder({2.0, 0.65});
  EXPECT_EQ(folder.Fold(1.0, map), 150u);  // window: 2 bins
  EXPECT_EQ(map.counts[map.layout.Index(0, 5)], 1150u);
  EXPECT_EQ(map.counts[map.layout.Index(0, 4)], 0u);
  EXPECT_EQ(map.counts[map.layout.Index(0, 7)], 0u);
  EXPECT_EQ(map.counts[map.layout.Index(0, 12)], 400u);
  EXPECT_DOUBLE_EQ(map.disparity_sum[map.layout.Index(0, 5)], 14000.0 + 1690.0 + 320.0);
  EXPECT_DOUBLE_EQ(map.column_sum[map.layout.Index(0, 5)], 11500.0);
  EXPECT_EQ(map.TotalCount(), 1550u);
}

TEST(DepthFoldTest, RatioAndWindowBounds) {
  // 64.9 % of the peak folds with a ratio of 0.65; 65 % (less than the
  // ratio folds) and 66 % do not.
  for (const auto& [count, folded] :
       {std::pair<std::uint32_t, bool>{649, true}, {650, false}, {660, false}}) {
    XhMap map = Map();
    Put(map, 5, 1000, 14.0);
    Put(map, 6, count, 15.0);
    DepthFolder({2.0, 0.65}).Fold(0.5, map);  // window: 1 bin
    EXPECT_EQ(map.counts[map.layout.Index(0, 6)] == 0, folded) << count;
  }
  // Two bins away: inside a window of 2 bins (noise 0.51 px reaches 1.02
  // bins), outside one of 1 bin (noise 0.5 px reaches 1.0).
  for (const auto& [noise, folded] : {std::pair<double, bool>{0.51, true}, {0.5, false}}) {
    XhMap map = Map();
    Put(map, 5, 1000, 14.0);
    Put(map, 7, 100, 16.0);
    DepthFolder({2.0, 0.65}).Fold(noise, map);
    EXPECT_EQ(map.counts[map.layout.Index(0, 7)] == 0, folded) << noise;
  }
  // A plateau (a slanted face) keeps its cells; no noise or no window, no fold.
  XhMap plateau = Map();
  for (int b = 3; b < 8; ++b) Put(plateau, b, 500 + 10 * b, 9.0 + b);
  EXPECT_EQ(DepthFolder({2.0, 0.65}).Fold(1.0, plateau), 0u);
  EXPECT_EQ(DepthFolder({0.0, 0.65}).Fold(1.0, plateau), 0u);
  EXPECT_EQ(DepthFolder({2.0, 0.65}).Fold(0.0, plateau), 0u);
}

TEST(DepthFoldTest, RefusesUnusableOptions) {
  EXPECT_THROW(DepthFolder({-0.1, 0.5}), std::invalid_argument);
  EXPECT_THROW(DepthFolder({10.1, 0.5}), std::invalid_argument);
  EXPECT_THROW(DepthFolder({2.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(DepthFolder({2.0, 1.01}), std::invalid_argument);
  EXPECT_NO_THROW(DepthFolder({10.0, 1.0}));
}

}  // namespace
}  // namespace xhmap::xh
