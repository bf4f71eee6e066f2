// The registered DDS type names must be exactly the ones rosidl gives the ROS 2
// messages, or ROS 2 nodes will not match our topics.
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "DiagnosticArrayPubSubTypes.h"
#include "DisparityImagePubSubTypes.h"
#include "ImagePubSubTypes.h"
#include "ImuPubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "PoseWithCovariancePubSubTypes.h"
#include "TFMessagePubSubTypes.h"
#include "TransformStampedPubSubTypes.h"
#include "XHMapPubSubTypes.h"

namespace {

template <typename PubSubType>
std::string NameOf() {
  PubSubType type;
  return type.getName();
}

TEST(TypeNamesTest, RosTypesUseRosidlNames) {
  EXPECT_EQ(NameOf<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>(),
            "nav_msgs::msg::dds_::OccupancyGrid_");
  EXPECT_EQ(NameOf<stereo_msgs::msg::dds_::DisparityImage_PubSubType>(),
            "stereo_msgs::msg::dds_::DisparityImage_");
  EXPECT_EQ(NameOf<sensor_msgs::msg::dds_::Image_PubSubType>(), "sensor_msgs::msg::dds_::Image_");
  EXPECT_EQ(NameOf<sensor_msgs::msg::dds_::Imu_PubSubType>(), "sensor_msgs::msg::dds_::Imu_");
  EXPECT_EQ(NameOf<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>(),
            "diagnostic_msgs::msg::dds_::DiagnosticArray_");
  EXPECT_EQ(NameOf<geometry_msgs::msg::dds_::PoseWithCovariance_PubSubType>(),
            "geometry_msgs::msg::dds_::PoseWithCovariance_");
  EXPECT_EQ(NameOf<tf2_msgs::msg::dds_::TFMessage_PubSubType>(), "tf2_msgs::msg::dds_::TFMessage_");
  EXPECT_EQ(NameOf<geometry_msgs::msg::dds_::TransformStamped_PubSubType>(),
            "geometry_msgs::msg::dds_::TransformStamped_");
}

TEST(TypeNamesTest, ProjectTypesFollowTheSameConvention) {
  EXPECT_EQ(NameOf<xhmap_msgs::msg::dds_::XHMap_PubSubType>(), "xhmap_msgs::msg::dds_::XHMap_");
  EXPECT_EQ(NameOf<xhmap_msgs::msg::dds_::ObstacleArray_PubSubType>(),
            "xhmap_msgs::msg::dds_::ObstacleArray_");
}

TEST(TypeNamesTest, QuaternionDefaultsToIdentity) {
  geometry_msgs::msg::dds_::Quaternion_ q;
  EXPECT_EQ(q.w(), 1.0);
  EXPECT_EQ(q.x(), 0.0);
  nav_msgs::msg::dds_::OccupancyGrid_ grid;
  EXPECT_EQ(grid.info().origin().orientation().w(), 1.0);
}

TEST(TypeNamesTest, FixedArraysHaveRosSizes) {
  sensor_msgs::msg::dds_::Imu_ imu;
  EXPECT_EQ(imu.orientation_covariance().size(), 9u);
  geometry_msgs::msg::dds_::PoseWithCovariance_ pose;
  EXPECT_EQ(pose.covariance().size(), 36u);
}

// Serialized sizes pin the wire layout: a field in the wrong order or of the
// wrong width changes them. Header(stamp 8 + frame_id "base_link": 4+10) ...
TEST(TypeNamesTest, OccupancyGridWireLayout) {
  nav_msgs::msg::dds_::OccupancyGrid_PubSubType type;
  nav_msgs::msg::dds_::OccupancyGrid_ grid;
  grid.header().frame_id("base_link");
  grid.info().width(3);
  grid.info().height(2);
  grid.data().assign(6, 0);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&grid)());
  ASSERT_TRUE(type.serialize(&grid, &payload));
  // 4 encapsulation + 8 stamp + 4+10 frame_id (+2 pad) + 8 load time
  // + 4 resolution + 4 width + 4 height (+4 pad) + 56 pose + 4+6 data.
  EXPECT_EQ(payload.length, 4u + 8u + 14u + 2u + 8u + 4u + 4u + 4u + 4u + 56u + 4u + 6u);
}

// TFMessage of one transform: 4 encapsulation + 4 sequence length, then the
// TransformStamped: 8 stamp + 4+10 "base_link" (+2 pad) + 4+12 "camera_link"
// (+4 pad: the doubles start at body offset 48) + 24 translation + 32
// rotation.
TEST(TypeNamesTest, TfMessageWireLayout) {
  tf2_msgs::msg::dds_::TFMessage_PubSubType type;
  tf2_msgs::msg::dds_::TFMessage_ message;
  message.transforms().resize(1);
  message.transforms()[0].header().frame_id("base_link");
  message.transforms()[0].child_frame_id("camera_link");
  EXPECT_EQ(message.transforms()[0].transform().rotation().w(), 1.0);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
  ASSERT_TRUE(type.serialize(&message, &payload));
  EXPECT_EQ(payload.length, 4u + 4u + 8u + 14u + 2u + 16u + 4u + 24u + 32u);
}

}  // namespace
