#include "services/obstacle/xh/xh_map.h"

#include <gtest/gtest.h>

namespace xhmap::xh {
namespace {

constexpr double kPrecision = 1e-9;

TEST(AccumulateXhMapTest, CountsPixelsPerBandAndBin) {
  XhMapOptions o;
  o.band_count = 2;
  o.min_disparity_px = 4.0;
  o.max_disparity_px = 6.0;
  const XhMapLayout l(o, 4);                                     // bands {0,1}, {2,3}; bins 4, 5, 6
  cv::Mat d = (cv::Mat_<float>(3, 4) << 4.0f, 4.2f, 6.0f, 0.0f,  //
               5.0f, 9.0f, 6.4f, -1.0f,                          //
               4.0f, 3.0f, 5.6f, 5.6f);
  XhMap map;
  map.Reset(l);
  AccumulateXhMap(d, 1, map);      // row 0 skipped
  EXPECT_EQ(map.Count(0, 0), 1u);  // (2,0): 4.0
  EXPECT_EQ(map.Count(0, 1), 1u);  // (1,0): 5.0
  EXPECT_EQ(map.Count(0, 2), 0u);
  EXPECT_EQ(map.Count(1, 2), 3u);  // 6.4, 5.6, 5.6
  EXPECT_EQ(map.TotalCount(), 5u);
  EXPECT_NEAR(map.column_sum[l.Index(1, 2)], 2 + 2 + 3, kPrecision);
  EXPECT_NEAR(map.disparity_sum[l.Index(1, 2)], 6.4 + 5.6 + 5.6, 1e-5);

  cv::Mat bytes = (cv::Mat_<std::uint8_t>(1, 4) << 4, 5, 6, 7);
  map.Reset(l);
  AccumulateXhMap(bytes, 0, map);
  EXPECT_EQ(map.Count(0, 0), 1u);
  EXPECT_EQ(map.Count(0, 1), 1u);
  EXPECT_EQ(map.Count(1, 2), 1u);
  EXPECT_EQ(map.TotalCount(), 3u);
}

}  // namespace
}  // namespace xhmap::xh
