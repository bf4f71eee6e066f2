#include "services/common/dds/environment.h"

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace xhmap::dds {
namespace {

using Peers = std::vector<std::string>;

constexpr const char* kVariables[] = {"ROS_DOMAIN_ID", "ROS_LOCALHOST_ONLY",
                                      "ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_STATIC_PEERS"};

// Every test starts and ends with none of the ROS 2 variables set.
class EnvironmentTest : public ::testing::Test {
 protected:
  void SetUp() override { UnsetAll(); }
  void TearDown() override { UnsetAll(); }
  static void UnsetAll() {
    for (const char* name : kVariables) unsetenv(name);
  }
  static void Set(const char* name, const std::string& value) { setenv(name, value.c_str(), 1); }
  // The one warning, which must name 'variable'.
  static std::string OnlyWarning(const RosEnvironment& env, const char* variable) {
    EXPECT_EQ(env.warnings.size(), 1u);
    if (env.warnings.empty()) return "";
    EXPECT_NE(env.warnings[0].find(variable), std::string::npos) << env.warnings[0];
    return env.warnings[0];
  }
};

TEST_F(EnvironmentTest, NothingSetLeavesTheConfiguredTransport) {
  const RosEnvironment env = ReadRosEnvironment();
  EXPECT_EQ(env.domain_id, 0);
  EXPECT_EQ(env.range, DiscoveryRange::kSubnet);  // rcl's meaning of unset
  EXPECT_TRUE(env.static_peers.empty());
  EXPECT_TRUE(env.warnings.empty());
  for (const char* configured : {"default", "localhost", "udp", "discovery_client"}) {
    const Discovery d = ResolveDiscovery(env, configured);
    EXPECT_EQ(d.transport_profile, configured);
    EXPECT_FALSE(d.off);
    EXPECT_TRUE(d.initial_peers.empty());
  }
}

// Unset and SUBNET are one: the same participant from every configured profile.
TEST_F(EnvironmentTest, UnsetRangeIsSubnet) {
  const RosEnvironment unset = ReadRosEnvironment();
  Set("ROS_AUTOMATIC_DISCOVERY_RANGE", "SUBNET");
  const RosEnvironment subnet = ReadRosEnvironment();
  for (const char* configured : {"default", "localhost", "udp", "discovery_client"}) {
    const Discovery a = ResolveDiscovery(unset, configured);
    const Discovery b = ResolveDiscovery(subnet, configured);
    EXPECT_EQ(a.transport_profile, b.transport_profile) << configured;
    EXPECT_EQ(a.off, b.off) << configured;
    EXPECT_EQ(a.initial_peers, b.initial_peers) << configured;
  }
}

TEST_F(EnvironmentTest, EmptyVariablesCountAsUnset) {
  for (const char* name : kVariables) Set(name, "");
  const RosEnvironment env = ReadRosEnvironment();
  EXPECT_EQ(env.domain_id, 0);
  EXPECT_EQ(env.range, DiscoveryRange::kSubnet);
  EXPECT_TRUE(env.static_peers.empty());
  EXPECT_TRUE(env.warnings.empty());
}

TEST_F(EnvironmentTest, DomainIdRange) {
  for (const auto& [text, id] : std::vector<std::pair<std::string, int>>{
           {"0", 0}, {"42", 42}, {"232", 232}, {"  5", 5}, {"+7", 7}, {"0x10", 16}, {"010", 8}}) {
    Set("ROS_DOMAIN_ID", text);
    const RosEnvironment env = ReadRosEnvironment();
    EXPECT_EQ(env.domain_id, id) << "'" << text << "'";
    EXPECT_TRUE(env.warnings.empty()) << "'" << text << "'";
  }
}

TEST_F(EnvironmentTest, DomainIdWithCharactersAfterTheNumberIsReadAsRclDoes) {
  Set("ROS_DOMAIN_ID", "5x");
  const RosEnvironment env = ReadRosEnvironment();
  EXPECT_EQ(env.domain_id, 5);
  EXPECT_NE(OnlyWarning(env, "ROS_DOMAIN_ID").find("'x'"), std::string::npos);
  Set("ROS_DOMAIN_ID", "232 ");
  EXPECT_EQ(ReadRosEnvironment().domain_id, 232);
}

TEST_F(EnvironmentTest, BadDomainIdIsNamedWithTheAcceptedValues) {
  for (const char* bad : {"233", "-1", "-0x1", "abc", " ", "x5", "99999999999999999999999"}) {
    Set("ROS_DOMAIN_ID", bad);
    try {
      ReadRosEnvironment();
      ADD_FAILURE() << "accepted ROS_DOMAIN_ID='" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()),
                std::string("ROS_DOMAIN_ID: got '") + bad + "', expected an integer in [0, 232]");
    }
  }
}

TEST_F(EnvironmentTest, EachRange) {
  for (const auto& [text, range] : std::vector<std::pair<std::string, DiscoveryRange>>{
           {"OFF", DiscoveryRange::kOff},
           {"LOCALHOST", DiscoveryRange::kLocalhost},
           {"SUBNET", DiscoveryRange::kSubnet},
           {"SYSTEM_DEFAULT", DiscoveryRange::kSystemDefault}}) {
    Set("ROS_AUTOMATIC_DISCOVERY_RANGE", text);
    const RosEnvironment env = ReadRosEnvironment();
    EXPECT_EQ(env.range, range) << text;
    EXPECT_TRUE(env.warnings.empty()) << text;
    EXPECT_EQ(DiscoveryRangeName(range), text);
  }
}

TEST_F(EnvironmentTest, UnknownRangeIsLocalhostWithAWarningAsRclDoes) {
  for (const char* bad : {"localhost", "SUBNET ", "ON", "1"}) {
    Set("ROS_AUTOMATIC_DISCOVERY_RANGE", bad);
    const RosEnvironment env = ReadRosEnvironment();
    EXPECT_EQ(env.range, DiscoveryRange::kLocalhost) << bad;
    const std::string warning = OnlyWarning(env, "ROS_AUTOMATIC_DISCOVERY_RANGE");
    EXPECT_NE(warning.find("OFF, LOCALHOST, SUBNET or SYSTEM_DEFAULT"), std::string::npos);
    EXPECT_NE(warning.find(std::string("'") + bad + "'"), std::string::npos) << warning;
  }
}

TEST_F(EnvironmentTest, LocalhostOnlyIsAnyValueStartingWithOne) {
  for (const char* on : {"1", "10", "1abc"}) {
    Set("ROS_LOCALHOST_ONLY", on);
    const RosEnvironment env = ReadRosEnvironment();
    EXPECT_EQ(env.range, DiscoveryRange::kLocalhost) << on;
  }
  for (const char* off : {"0", "true", " 1", "01"}) {
    Set("ROS_LOCALHOST_ONLY", off);
    const RosEnvironment env = ReadRosEnvironment();
    EXPECT_EQ(env.range, DiscoveryRange::kSubnet) << off;
  }
}

TEST_F(EnvironmentTest, LocalhostOnlyWinsOverRangeAndPeers) {
  Set("ROS_LOCALHOST_ONLY", "1");
  Set("ROS_AUTOMATIC_DISCOVERY_RANGE", "SUBNET");
  Set("ROS_STATIC_PEERS", "192.168.7.2");
  const RosEnvironment env = ReadRosEnvironment();
  EXPECT_EQ(env.range, DiscoveryRange::kLocalhost);
  EXPECT_TRUE(env.static_peers.empty());
  OnlyWarning(env, "ROS_LOCALHOST_ONLY");
  // ROS_LOCALHOST_ONLY=0 leaves them to decide.
  Set("ROS_LOCALHOST_ONLY", "0");
  const RosEnvironment off = ReadRosEnvironment();
  EXPECT_EQ(off.range, DiscoveryRange::kSubnet);
  EXPECT_EQ(off.static_peers, Peers{"192.168.7.2"});
}

TEST_F(EnvironmentTest, StaticPeersAreSplitOnSemicolons) {
  Set("ROS_STATIC_PEERS", ";;127.0.0.1;;robot.local;");
  const RosEnvironment env = ReadRosEnvironment();
  EXPECT_EQ(env.static_peers, (Peers{"127.0.0.1", "robot.local"}));
  EXPECT_EQ(env.range, DiscoveryRange::kSubnet);  // unset: SUBNET, as rcl
  Set("ROS_STATIC_PEERS", ";;");
  EXPECT_TRUE(ReadRosEnvironment().static_peers.empty());
}

TEST_F(EnvironmentTest, StaticPeerLengthLimit) {
  const std::string longest(255, 'a'), too_long(256, 'b');
  Set("ROS_STATIC_PEERS", longest + ";" + too_long + ";10.0.0.1");
  const RosEnvironment env = ReadRosEnvironment();
  EXPECT_EQ(env.static_peers, (Peers{longest, "10.0.0.1"}));
  EXPECT_NE(OnlyWarning(env, "ROS_STATIC_PEERS").find("256"), std::string::npos);
}

TEST_F(EnvironmentTest, StaticPeersIgnoredWhenOffOrSystemDefault) {
  Set("ROS_STATIC_PEERS", "127.0.0.1");
  Set("ROS_AUTOMATIC_DISCOVERY_RANGE", "OFF");
  RosEnvironment env = ReadRosEnvironment();
  EXPECT_TRUE(env.static_peers.empty());
  OnlyWarning(env, "ROS_STATIC_PEERS");
  Set("ROS_AUTOMATIC_DISCOVERY_RANGE", "SYSTEM_DEFAULT");
  env = ReadRosEnvironment();
  OnlyWarning(env, "ROS_STATIC_PEERS");
  EXPECT_TRUE(ResolveDiscovery(env, "localhost").initial_peers.empty());
}

// The profile each range maps to, from each configured transport.
TEST_F(EnvironmentTest, RangeToProfile) {
  RosEnvironment env;
  env.static_peers = {"10.1.2.3"};
  env.range = DiscoveryRange::kOff;
  for (const char* configured : {"default", "localhost", "udp", "discovery_client"}) {
    Discovery d = ResolveDiscovery(env, configured);
    EXPECT_EQ(d.transport_profile, "localhost");
    EXPECT_TRUE(d.off);
  }
  env.range = DiscoveryRange::kLocalhost;
  for (const char* configured : {"default", "localhost", "udp", "discovery_client"}) {
    const Discovery d = ResolveDiscovery(env, configured);
    EXPECT_EQ(d.transport_profile, "localhost");
    EXPECT_FALSE(d.off);
    EXPECT_EQ(d.initial_peers, (Peers{"10.1.2.3", "127.0.0.1"}));
  }
  env.range = DiscoveryRange::kSubnet;  // the configured profile, as rmw_fastrtps keeps its own
  for (const char* configured : {"default", "localhost", "udp", "discovery_client"}) {
    EXPECT_EQ(ResolveDiscovery(env, configured).transport_profile, configured);
  }
  EXPECT_EQ(ResolveDiscovery(env, "udp").initial_peers, (Peers{"10.1.2.3", "239.255.0.1"}));
  env.static_peers.clear();
  EXPECT_TRUE(ResolveDiscovery(env, "default").initial_peers.empty());
  env.range = DiscoveryRange::kSystemDefault;
  const Discovery d = ResolveDiscovery(env, "udp");
  EXPECT_EQ(d.transport_profile, "");
  EXPECT_FALSE(d.off);
  EXPECT_TRUE(d.initial_peers.empty());
}

TEST(TopicNameTest, PrefixesAndNamespaces) {
  EXPECT_EQ(TopicName("", "obstacles/grid"), "rt/obstacles/grid");
  EXPECT_EQ(TopicName("robot1", "obstacles/grid"), "rt/robot1/obstacles/grid");
  EXPECT_EQ(TopicName("/robot1/", "/stereo/disparity"), "rt/robot1/stereo/disparity");
}

}  // namespace
}  // namespace xhmap::dds
