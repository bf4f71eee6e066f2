#include "services/common/service/service_options.h"

#include <cstdlib>

#include <gtest/gtest.h>

namespace xhmap::service {
namespace {

CommandLine Parse(std::vector<std::string> args, std::vector<std::string> extra = {}) {
  std::vector<char*> argv;
  static std::string program = "svc";
  argv.push_back(program.data());
  for (auto& a : args) argv.push_back(a.data());
  return ParseCommandLine(static_cast<int>(argv.size()), argv.data(), "default.yaml", extra);
}

TEST(ServiceOptionsTest, ParsesCommonFlags) {
  const CommandLine c = Parse({"--config", "x.yaml", "--domain", "7", "--profiles", "p.xml"});
  EXPECT_EQ(c.config_path, "x.yaml");
  EXPECT_EQ(c.domain_id, 7);
  EXPECT_EQ(c.profiles_file, "p.xml");
  EXPECT_FALSE(c.help);
  EXPECT_EQ(Parse({}).config_path, "default.yaml");
}

TEST(ServiceOptionsTest, ExtraFlagWithCount) {
  const CommandLine c = Parse({"--calibrate", "30"}, {"--calibrate"});
  EXPECT_EQ(c.extra, "--calibrate");
  EXPECT_EQ(c.extra_count, 30);
}

TEST(ServiceOptionsTest, RejectsUnknownAndBadValues) {
  EXPECT_THROW(Parse({"--bogus"}), std::invalid_argument);
  EXPECT_THROW(Parse({"--config"}), std::invalid_argument);
  EXPECT_THROW(Parse({"--domain", "300"}), std::invalid_argument);
  EXPECT_THROW(Parse({"--domain", "4x"}), std::invalid_argument);
}

TEST(ServiceOptionsTest, DdsSection) {
  const auto d =
      config::Dictionary::LoadString("dds: {transport: udp, namespace: robot1, domain_id: 12}\n");
  const DdsOptions o = CreateDdsOptions(d.GetDictionary("dds"));
  EXPECT_EQ(o.transport, "udp");
  EXPECT_EQ(o.ros_namespace, "robot1");
  EXPECT_EQ(o.domain_id, 12);
  const auto bad = config::Dictionary::LoadString("dds: {transport: tcp}\n", "s.yaml");
  try {
    CreateDdsOptions(bad.GetDictionary("dds"));
    FAIL() << "accepted transport tcp";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("s.yaml: dds.transport: got 'tcp'", 0), 0u);
  }
}

TEST(ServiceOptionsTest, EnvironmentOverridesAsRos2Does) {
  setenv("ROS_DOMAIN_ID", "33", 1);
  setenv("ROS_LOCALHOST_ONLY", "1", 1);
  DdsOptions o;
  o.transport = "udp";
  const auto p = ResolveParticipantOptions(o, "n");
  EXPECT_EQ(p.domain_id, 33);
  EXPECT_EQ(p.transport_profile, "localhost");
  o.domain_id = 5;
  EXPECT_EQ(ResolveParticipantOptions(o, "n").domain_id, 5);
  unsetenv("ROS_DOMAIN_ID");
  unsetenv("ROS_LOCALHOST_ONLY");
}

}  // namespace
}  // namespace xhmap::service
