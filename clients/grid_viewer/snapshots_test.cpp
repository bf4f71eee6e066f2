#include "clients/grid_viewer/snapshots.h"

#include <cstdio>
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

TEST(SnapshotsTest, DiscMapFromAMono8Message) {
  sensor_msgs::msg::dds_::Image_ msg;
  msg.encoding("mono8");
  msg.width(3);
  msg.height(2);
  msg.step(4);  // one byte of padding per row
  msg.data({1, 2, 3, 0, 4, 5, 6, 0});
  cv::Mat image;
  ASSERT_TRUE(FromMonoImageMessage(msg, image));
  ASSERT_EQ(image.size(), cv::Size(3, 2));
  EXPECT_EQ(image.at<unsigned char>(0, 2), 3);
  EXPECT_EQ(image.at<unsigned char>(1, 0), 4);
  const cv::Mat before = image.clone();
  msg.data().pop_back();  // shorter than step * height
  EXPECT_FALSE(FromMonoImageMessage(msg, image));
  msg.data().push_back(0);
  msg.encoding("rgb8");
  EXPECT_FALSE(FromMonoImageMessage(msg, image));
  msg.encoding("mono8");
  msg.step(2);  // less than a row
  EXPECT_FALSE(FromMonoImageMessage(msg, image));
  EXPECT_EQ(cv::countNonZero(image != before), 0);
  const std::string dir = ::testing::TempDir();
  WriteDiscMapSnapshot(dir, image);
  const std::string path = dir + "/disc_map.png";
  EXPECT_EQ(std::remove(path.c_str()), 0) << path;
}

}  // namespace
}  // namespace xhmap::clients
