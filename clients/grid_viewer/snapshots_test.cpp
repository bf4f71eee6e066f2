#include "clients/grid_viewer/snapshots.h"

#include <limits>

#include <gtest/gtest.h>

#include "services/obstacle/obstacle_conversions.h"

namespace xhmap::clients {
namespace {

TEST(SnapshotsTest, XHMapSurvivesTheMessage) {
  xh::XhMapOptions options;
  options.band_count = 20;
  options.min_disparity_px = 9.0;
  options.max_disparity_px = 40.0;
  xh::XhMap map;
  map.Reset(xh::XhMapLayout(options, 640));
  for (std::size_t i = 0; i < map.counts.size(); ++i) map.counts[i] = static_cast<uint32_t>(i * 3);
  xhmap_msgs::msg::dds_::XHMap_ msg;
  obstacle::ToXHMapMessage(map, xh::FrameGeometry{}, std_msgs::msg::dds_::Header_{}, msg);
  xh::XhMap back;
  ASSERT_TRUE(FromXHMapMessage(msg, back));
  EXPECT_EQ(back.layout.bands(), 20);
  EXPECT_EQ(back.layout.bins(), map.layout.bins());
  EXPECT_EQ(back.layout.image_width(), 640);
  EXPECT_NEAR(back.layout.BinCentre(0), 9.0, 1e-6);
  EXPECT_EQ(back.counts, map.counts);
  msg.counts().pop_back();
  EXPECT_FALSE(FromXHMapMessage(msg, back));
}

TEST(SnapshotsTest, GridSurvivesTheMessage) {
  xh::OccupancyGrid grid;
  grid.resolution_m = 0.1;
  grid.width = 3;
  grid.height = 2;
  grid.origin_y_m = -0.1;
  grid.data = {0, -1, 100, 50, 0, -1};
  nav_msgs::msg::dds_::OccupancyGrid_ msg;
  obstacle::ToOccupancyGridMessage(grid, std_msgs::msg::dds_::Header_{}, msg);
  xh::OccupancyGrid back;
  ASSERT_TRUE(FromGridMessage(msg, back));
  EXPECT_EQ(back.data, grid.data);
  EXPECT_EQ(back.width, 3);
  EXPECT_NEAR(back.origin_y_m, -0.1, 1e-12);
  msg.info().width(4);
  EXPECT_FALSE(FromGridMessage(msg, back));
}

TEST(SnapshotsTest, TracksFromTheMessageSkipNonFinite) {
  xhmap_msgs::msg::dds_::ObstacleArray_ msg;
  xhmap_msgs::msg::dds_::Obstacle_ o;
  o.id(7);
  o.position().x(2.5);
  o.position().y(-0.4);
  o.velocity().y(0.1);
  o.size().y(0.5);
  o.detection_count(12);
  o.age(0.8);
  msg.obstacles().push_back(o);
  o.id(8);
  o.position().x(std::numeric_limits<double>::quiet_NaN());
  msg.obstacles().push_back(o);
  std::vector<xh::TrackMark> tracks;
  std::vector<TrackLine> lines;
  FromTracksMessage(msg, tracks, lines);
  ASSERT_EQ(tracks.size(), 1u);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].id, 7u);
  EXPECT_DOUBLE_EQ(lines[0].x_m, 2.5);
  EXPECT_DOUBLE_EQ(lines[0].vy_mps, 0.1);
  EXPECT_EQ(lines[0].detections, 12u);
  EXPECT_DOUBLE_EQ(lines[0].age_s, 0.8);
  EXPECT_EQ(tracks[0].id, 7u);
  EXPECT_DOUBLE_EQ(tracks[0].x_m, 2.5);
  EXPECT_DOUBLE_EQ(tracks[0].y_m, -0.4);
  EXPECT_DOUBLE_EQ(tracks[0].vy_mps, 0.1);
  EXPECT_DOUBLE_EQ(tracks[0].width_m, 0.5);
}

}  // namespace
}  // namespace xhmap::clients
