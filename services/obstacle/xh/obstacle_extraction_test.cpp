#include "services/obstacle/xh/obstacle_extraction.h"

#include <gtest/gtest.h>

#include "services/obstacle/xh/xh_map_testing.h"

namespace xhmap::xh {
namespace {

using testing::MakeXhMap;
using testing::SetCell;

constexpr double kPrecision = 1e-9;

XhMap Map() { return MakeXhMap(8, 10.0, 20.0, 80); }

GroundProjection Projection() {
  GroundProjection p;
  p.geometry = geometry::StereoIntrinsics{100.0, 0.2, 39.5, 30.0};  // f B = 20 px m
  p.camera_height_m = 0.5;
  return p;
}

ExtractionOptions Options() {
  ExtractionOptions o;
  o.min_detection_pixels = 30;
  return o;
}

// Cells with at least 10 pixels, whatever their area.
EvidenceOptions Evidence() {
  EvidenceOptions e;
  e.occupied_min_count = 10;
  e.occupied_min_area_m2 = 0.0;
  e.saturation_area_m2 = 1.0;
  return e;
}

TEST(ObstacleExtractionTest, TwoGroupsWithCentroidsAndSizes) {
  XhMap m = Map();
  // Near group: bands 1-2 at bin 8 (d = 18), 40 + 60 pixels.
  SetCell(m, 1, 8, 40, 15.0, 18.0);
  SetCell(m, 2, 8, 60, 25.0, 18.0);
  // Far group: band 6, bins 0-1 (d = 10, 11), 50 + 50 pixels.
  SetCell(m, 6, 0, 50, 65.0, 10.0);
  SetCell(m, 6, 1, 50, 66.0, 11.0);
  // Noise below the cell threshold.
  SetCell(m, 4, 4, 9, 45.0, 14.0);
  ObstacleExtractor e(Options(), Evidence());
  std::vector<Detection> out;
  e.Extract(m, Projection(), out);
  ASSERT_EQ(out.size(), 2u);
  const Detection& near = out[0];
  EXPECT_EQ(near.pixel_count, 100u);
  EXPECT_EQ(near.cell_count, 2);
  EXPECT_NEAR(near.u_px, 21.0, kPrecision);  // (40 * 15 + 60 * 25) / 100
  EXPECT_NEAR(near.disparity_px, 18.0, kPrecision);
  EXPECT_NEAR(near.depth_m, 20.0 / 18.0, kPrecision);
  EXPECT_NEAR(near.lateral_m, (21.0 - 39.5) * near.depth_m / 100.0, kPrecision);
  EXPECT_NEAR(near.x_m, near.depth_m, kPrecision);  // no pitch
  EXPECT_NEAR(near.y_m, -near.lateral_m, kPrecision);
  EXPECT_NEAR(near.width_m, 20.0 * near.depth_m / 100.0, kPrecision);  // columns 10..29
  EXPECT_NEAR(near.depth_extent_m, 20.0 / 17.5 - 20.0 / 18.5, kPrecision);
  EXPECT_EQ(near.first_band, 1);
  EXPECT_EQ(near.last_band, 2);
  EXPECT_EQ(near.first_bin, 8);
  EXPECT_EQ(near.last_bin, 8);
  const Detection& far = out[1];
  EXPECT_EQ(far.pixel_count, 100u);
  EXPECT_NEAR(far.disparity_px, 10.5, kPrecision);
  EXPECT_NEAR(far.depth_extent_m, 20.0 / 9.5 - 20.0 / 11.5, kPrecision);
  EXPECT_GT(far.depth_m, near.depth_m);
}

TEST(ObstacleExtractionTest, DiagonalCellsJoinOnlyWithEightConnectivity) {
  XhMap m = Map();
  SetCell(m, 3, 4, 40, 35.0, 14.0);
  SetCell(m, 4, 5, 40, 45.0, 15.0);
  std::vector<Detection> out;
  ObstacleExtractor eight(Options(), Evidence());
  eight.Extract(m, Projection(), out);
  EXPECT_EQ(out.size(), 1u);
  ExtractionOptions o = Options();
  o.eight_connected = false;
  ObstacleExtractor four(o, Evidence());
  four.Extract(m, Projection(), out);
  EXPECT_EQ(out.size(), 2u);
}

TEST(ObstacleExtractionTest, CellsNeedTheirVisibleArea) {
  XhMap m = Map();
  SetCell(m, 2, 8, 400, 25.0, 18.0);  // 400 px at d = 18, B = 0.2 m: 0.049 m^2
  EvidenceOptions e = Evidence();
  e.occupied_min_area_m2 = 0.05;
  std::vector<Detection> out;
  ObstacleExtractor strict(Options(), e);
  strict.Extract(m, Projection(), out);
  EXPECT_TRUE(out.empty());
  e.occupied_min_area_m2 = 0.04;
  ObstacleExtractor loose(Options(), e);
  loose.Extract(m, Projection(), out);
  EXPECT_EQ(out.size(), 1u);
}

TEST(ObstacleExtractionTest, SmallGroupsAreDropped) {
  XhMap m = Map();
  SetCell(m, 0, 0, 20, 5.0, 10.0);  // one cell, 20 < 30 pixels
  std::vector<Detection> out(3);
  ObstacleExtractor e(Options(), Evidence());
  e.Extract(m, Projection(), out);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace xhmap::xh
