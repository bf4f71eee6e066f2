#include "services/common/dds/environment.h"

#include <cstdlib>

#include <gtest/gtest.h>

namespace xhmap::dds {
namespace {

class EnvironmentTest : public ::testing::Test {
 protected:
  void TearDown() override {
    unsetenv("ROS_DOMAIN_ID");
    unsetenv("ROS_LOCALHOST_ONLY");
  }
};

TEST_F(EnvironmentTest, DefaultsWhenUnset) {
  unsetenv("ROS_DOMAIN_ID");
  unsetenv("ROS_LOCALHOST_ONLY");
  const RosEnvironment env = ReadRosEnvironment();
  EXPECT_EQ(env.domain_id, 0);
  EXPECT_FALSE(env.localhost_only);
  EXPECT_EQ(EffectiveTransportProfile(env, "udp"), "udp");
}

TEST_F(EnvironmentTest, DomainAndLocalhostOnly) {
  setenv("ROS_DOMAIN_ID", "42", 1);
  setenv("ROS_LOCALHOST_ONLY", "1", 1);
  const RosEnvironment env = ReadRosEnvironment();
  EXPECT_EQ(env.domain_id, 42);
  EXPECT_TRUE(env.localhost_only);
  EXPECT_EQ(EffectiveTransportProfile(env, "default"), "localhost");
}

TEST_F(EnvironmentTest, LocalhostOnlyZeroIsOff) {
  setenv("ROS_LOCALHOST_ONLY", "0", 1);
  EXPECT_FALSE(ReadRosEnvironment().localhost_only);
}

TEST_F(EnvironmentTest, BadDomainIsNamed) {
  for (const char* bad : {"abc", "-1", "233", "7x"}) {
    setenv("ROS_DOMAIN_ID", bad, 1);
    try {
      ReadRosEnvironment();
      ADD_FAILURE() << "accepted ROS_DOMAIN_ID=" << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("ROS_DOMAIN_ID"), std::string::npos);
    }
  }
}

TEST(TopicNameTest, PrefixesAndNamespaces) {
  EXPECT_EQ(TopicName("", "obstacles/grid"), "rt/obstacles/grid");
  EXPECT_EQ(TopicName("robot1", "obstacles/grid"), "rt/robot1/obstacles/grid");
  EXPECT_EQ(TopicName("/robot1/", "/stereo/disparity"), "rt/robot1/stereo/disparity");
}

}  // namespace
}  // namespace xhmap::dds
