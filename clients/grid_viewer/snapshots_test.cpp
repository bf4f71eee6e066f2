#include "clients/grid_viewer/snapshots.h"

#include <limits>

#include <gtest/gtest.h>

namespace xhmap::clients {
namespace {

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
  std::vector<pictures::TrackMark> tracks;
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
