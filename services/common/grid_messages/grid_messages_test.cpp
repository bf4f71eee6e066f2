#include "services/common/grid_messages/grid_messages.h"

#include <cstdint>

#include <gtest/gtest.h>

#include "services/common/grid/cell_values.h"

namespace xhmap::grid {
namespace {

// 3 x 2 cells of 0.1 m with unknown, free and occupied values.
OccupancyGrid SmallGrid() {
  OccupancyGrid grid;
  grid.resolution_m = 0.1;
  grid.width = 3;
  grid.height = 2;
  grid.origin_y_m = -0.1;
  grid.data = {kOccupancyFree, kOccupancyUnknown, kOccupancyMax, 50,
               kOccupancyFree, kOccupancyUnknown};
  return grid;
}

TEST(GridMessagesTest, FollowsNavMsgsConventions) {
  const OccupancyGrid grid = SmallGrid();
  std_msgs::msg::dds_::Header_ header;
  header.frame_id("base_link");
  header.stamp().sec(5);
  nav_msgs::msg::dds_::OccupancyGrid_ out;
  ToOccupancyGridMessage(grid, header, out);
  EXPECT_EQ(out.header().frame_id(), "base_link");
  EXPECT_EQ(out.info().width(), 3u);
  EXPECT_EQ(out.info().height(), 2u);
  EXPECT_FLOAT_EQ(out.info().resolution(), 0.1f);
  EXPECT_EQ(out.info().origin().position().y(), -0.1);
  EXPECT_EQ(out.info().origin().orientation().w(), 1.0);
  ASSERT_EQ(out.data().size(), 6u);
  EXPECT_EQ(static_cast<std::int8_t>(out.data()[1]), -1);
  EXPECT_EQ(static_cast<std::int8_t>(out.data()[2]), 100);
}

TEST(GridMessagesTest, XHMapSurvivesTheMessage) {
  XhMapOptions options;
  options.band_count = 20;
  options.min_disparity_px = 9.0;
  options.max_disparity_px = 40.0;
  XhMap map;
  map.Reset(XhMapLayout(options, 640));
  for (std::size_t i = 0; i < map.counts.size(); ++i) map.counts[i] = static_cast<uint32_t>(i * 3);
  xhmap_msgs::msg::dds_::XHMap_ msg;
  ToXHMapMessage(map, geometry::StereoIntrinsics{}, std_msgs::msg::dds_::Header_{}, msg);
  XhMap back;
  ASSERT_TRUE(FromXHMapMessage(msg, back));
  EXPECT_EQ(back.layout.bands(), 20);
  EXPECT_EQ(back.layout.bins(), map.layout.bins());
  EXPECT_EQ(back.layout.image_width(), 640);
  EXPECT_NEAR(back.layout.BinCentre(0), 9.0, 1e-6);
  EXPECT_EQ(back.counts, map.counts);
  msg.counts().pop_back();
  EXPECT_FALSE(FromXHMapMessage(msg, back));
}

TEST(GridMessagesTest, GridSurvivesTheMessage) {
  const OccupancyGrid grid = SmallGrid();
  nav_msgs::msg::dds_::OccupancyGrid_ msg;
  ToOccupancyGridMessage(grid, std_msgs::msg::dds_::Header_{}, msg);
  OccupancyGrid back;
  ASSERT_TRUE(FromOccupancyGridMessage(msg, back));
  EXPECT_EQ(back.data, grid.data);
  EXPECT_EQ(back.width, 3);
  EXPECT_NEAR(back.origin_y_m, -0.1, 1e-12);
  msg.info().width(4);
  EXPECT_FALSE(FromOccupancyGridMessage(msg, back));
}

TEST(GridMessagesTest, EveryCellValueRoundTrips) {
  OccupancyGrid grid;
  grid.resolution_m = 0.05;
  grid.width = 102;
  grid.height = 1;
  grid.origin_x_m = 0.25;
  grid.origin_y_m = -4.0;
  for (int v = kOccupancyUnknown; v <= kOccupancyMax; ++v) {
    grid.data.push_back(static_cast<std::int8_t>(v));
  }
  std_msgs::msg::dds_::Header_ header;
  header.frame_id("base_link");
  nav_msgs::msg::dds_::OccupancyGrid_ msg;
  ToOccupancyGridMessage(grid, header, msg);
  OccupancyGrid back;
  ASSERT_TRUE(FromOccupancyGridMessage(msg, back));
  EXPECT_EQ(back.data, grid.data);
  EXPECT_EQ(back.width, grid.width);
  EXPECT_EQ(back.height, grid.height);
  EXPECT_FLOAT_EQ(static_cast<float>(back.resolution_m), 0.05f);
  EXPECT_EQ(back.origin_x_m, 0.25);
  EXPECT_EQ(back.origin_y_m, -4.0);
  // And back to the same message.
  nav_msgs::msg::dds_::OccupancyGrid_ again;
  ToOccupancyGridMessage(back, header, again);
  EXPECT_EQ(again.data(), msg.data());
  EXPECT_EQ(again.info().resolution(), msg.info().resolution());
}

TEST(GridMessagesTest, RefusesInconsistentGrids) {
  nav_msgs::msg::dds_::OccupancyGrid_ msg;
  OccupancyGrid back;
  EXPECT_FALSE(FromOccupancyGridMessage(msg, back));  // no cells
  msg.info().width(2);
  msg.info().height(1);
  msg.info().resolution(0.1f);
  msg.data() = {0, 100};
  EXPECT_TRUE(FromOccupancyGridMessage(msg, back));
  msg.info().resolution(0.0f);
  EXPECT_FALSE(FromOccupancyGridMessage(msg, back));
}

TEST(GridMessagesTest, XHMapMessageCarriesTheCamera) {
  XhMapOptions options;
  XhMap map;
  map.Reset(XhMapLayout(options, 640));
  xhmap_msgs::msg::dds_::XHMap_ msg;
  ToXHMapMessage(map, geometry::StereoIntrinsics{500.0, 0.1, 320.0, 240.0},
                 std_msgs::msg::dds_::Header_{}, msg);
  EXPECT_EQ(msg.f(), 500.0f);
  EXPECT_EQ(msg.t(), 0.1f);
  EXPECT_EQ(msg.cx(), 320.0f);
  EXPECT_EQ(msg.band_width(), 32u);
  EXPECT_EQ(msg.min_disparity(), 8.5f);
  EXPECT_EQ(msg.max_disparity(), 40.5f);
}

}  // namespace
}  // namespace xhmap::grid
