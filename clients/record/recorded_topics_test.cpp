#include "clients/record/recorded_topics.h"

#include <gtest/gtest.h>

#include "clients/record/message_definition.h"

namespace xhmap::record {
namespace {

TEST(RecordedTopicsTest, TakesRosAndDdsNames) {
  for (const char* given : {"/obstacles/grid", "obstacles/grid", "rt/obstacles/grid"}) {
    const auto topic = ResolveTopic(given);
    ASSERT_TRUE(topic.has_value()) << given;
    EXPECT_EQ(topic->ros_name, "/obstacles/grid");
    EXPECT_EQ(topic->dds_name, "rt/obstacles/grid");
    EXPECT_EQ(topic->kind.qos_profile, "map");
  }
  const auto namespaced = ResolveTopic("/robot1/tilt/imu");
  ASSERT_TRUE(namespaced.has_value());
  EXPECT_EQ(namespaced->dds_name, "rt/robot1/tilt/imu");
  EXPECT_EQ(namespaced->kind.ros_type, "sensor_msgs/msg/Imu");
}

TEST(RecordedTopicsTest, RefusesUnknownAndMalformedNames) {
  for (const char* given :
       {"/no/such", "", "/", "rt/", "/obstacles/grid/", "a//obstacles/grid", "/xobstacles/grid"}) {
    EXPECT_FALSE(ResolveTopic(given).has_value()) << given;
  }
}

TEST(RecordedTopicsTest, ResolvesAListOnceEachInOrder) {
  std::string unknown;
  const auto topics =
      ResolveTopics({"/obstacles/grid", "tilt/imu", "rt/obstacles/grid", "/tilt/imu"}, &unknown);
  ASSERT_TRUE(topics.has_value());
  ASSERT_EQ(topics->size(), 2u);
  EXPECT_EQ((*topics)[0].dds_name, "rt/obstacles/grid");
  EXPECT_EQ((*topics)[1].dds_name, "rt/tilt/imu");
  EXPECT_TRUE(unknown.empty());
  EXPECT_FALSE(ResolveTopics({"/tilt/imu", "/no/such", "/also/not"}, &unknown).has_value());
  EXPECT_EQ(unknown, "/no/such");
}

TEST(RecordedTopicsTest, AnnouncesTheRos2TypeNames) {
  EXPECT_EQ(DdsTypeName("nav_msgs/msg/OccupancyGrid"), "nav_msgs::msg::dds_::OccupancyGrid_");
  EXPECT_EQ(DdsTypeName("stereo_msgs/msg/DisparityImage"),
            "stereo_msgs::msg::dds_::DisparityImage_");
}

TEST(RecordedTopicsTest, EveryTopicHasItsFullDefinition) {
  for (const TopicKind& kind : KnownTopics()) {
    EXPECT_NO_THROW(FullMessageDefinition(kind.ros_type)) << kind.name;
  }
  for (const std::string& name : DefaultTopics()) EXPECT_TRUE(ResolveTopic(name)) << name;
}

TEST(RecordedTopicsTest, StatesTheOfferedQos) {
  EXPECT_NE(OfferedQosYaml("sensor_data").find("reliability: 2"), std::string::npos);
  EXPECT_NE(OfferedQosYaml("map").find("durability: 1"), std::string::npos);
  EXPECT_NE(OfferedQosYaml("default").find("depth: 10"), std::string::npos);
}

}  // namespace
}  // namespace xhmap::record
