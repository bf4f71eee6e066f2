// Pins the interop contract to literal values, so a change to the pattern
// that both peers would share (and so never notice) still fails a test.
#include "tests/interop/interop_pattern.h"

#include <cstdint>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace {

TEST(InteropPatternTest, GridValuesFollowTheFormula) {
  EXPECT_EQ(xhmap_interop_grid_value(0), -1);
  EXPECT_EQ(xhmap_interop_grid_value(1), 6);
  EXPECT_EQ(xhmap_interop_grid_value(2), 13);
  EXPECT_EQ(xhmap_interop_grid_value(14), 97);
  EXPECT_EQ(xhmap_interop_grid_value(15), 2);
  EXPECT_EQ(xhmap_interop_grid_value(850), 33);
}

TEST(InteropPatternTest, GridCoversUnknownFreeAndEveryOccupancy) {
  ASSERT_EQ(XHMAP_INTEROP_GRID_CELLS, 851u);
  std::set<int> seen;
  for (uint32_t i = 0; i < XHMAP_INTEROP_GRID_CELLS; ++i) {
    const int value = xhmap_interop_grid_value(i);
    ASSERT_GE(value, -1) << "cell " << i;
    ASSERT_LE(value, 100) << "cell " << i;
    seen.insert(value);
  }
  EXPECT_EQ(seen.size(), 102u);
}

TEST(InteropPatternTest, DisparityValuesFollowTheFormula) {
  // Multiples of 1/8 are exact in float, and peers compare them exactly.
  EXPECT_EQ(xhmap_interop_disparity_value(0, 0), 0.0f);
  EXPECT_EQ(xhmap_interop_disparity_value(1, 0), 0.375f);
  EXPECT_EQ(xhmap_interop_disparity_value(0, 1), 0.625f);
  EXPECT_EQ(xhmap_interop_disparity_value(213, 0), 79.875f);
  EXPECT_EQ(xhmap_interop_disparity_value(639, 479), 59.0f);
}

TEST(InteropPatternTest, DisparityGeometryIsConsistent) {
  EXPECT_EQ(XHMAP_INTEROP_DISPARITY_STEP, 4u * XHMAP_INTEROP_DISPARITY_WIDTH);
  EXPECT_EQ(XHMAP_INTEROP_DISPARITY_DATA_BYTES, 1228800u);
  EXPECT_EQ(XHMAP_INTEROP_DISPARITY_ROI_X_OFFSET + XHMAP_INTEROP_DISPARITY_ROI_WIDTH +
                XHMAP_INTEROP_DISPARITY_ROI_X_OFFSET,
            XHMAP_INTEROP_DISPARITY_WIDTH);
  EXPECT_EQ(XHMAP_INTEROP_DISPARITY_ROI_Y_OFFSET + XHMAP_INTEROP_DISPARITY_ROI_HEIGHT +
                XHMAP_INTEROP_DISPARITY_ROI_Y_OFFSET,
            XHMAP_INTEROP_DISPARITY_HEIGHT);
}

TEST(InteropPatternTest, FloatsAreStoredLittleEndian) {
  uint8_t bytes[4] = {0, 0, 0, 0};
  xhmap_interop_store_float_le(bytes, 1.0f);  // 0x3f800000
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x00);
  EXPECT_EQ(bytes[2], 0x80);
  EXPECT_EQ(bytes[3], 0x3f);
  const uint8_t minus_2_5[4] = {0x00, 0x00, 0x20, 0xc0};  // 0xc0200000
  EXPECT_EQ(xhmap_interop_load_float_le(minus_2_5), -2.5f);
}

TEST(InteropPatternTest, FilledImageHoldsEveryPixel) {
  std::vector<uint8_t> data(XHMAP_INTEROP_DISPARITY_DATA_BYTES, 0xff);
  xhmap_interop_fill_disparity_data(data.data());
  // Column u, row v sits at byte v * step + 4 * u.
  EXPECT_EQ(xhmap_interop_load_float_le(&data[0]), 0.0f);
  EXPECT_EQ(xhmap_interop_load_float_le(&data[4 * 1]), 0.375f);
  EXPECT_EQ(xhmap_interop_load_float_le(&data[XHMAP_INTEROP_DISPARITY_STEP]), 0.625f);
  EXPECT_EQ(xhmap_interop_load_float_le(&data[479 * XHMAP_INTEROP_DISPARITY_STEP + 4 * 639]),
            59.0f);
}

}  // namespace
