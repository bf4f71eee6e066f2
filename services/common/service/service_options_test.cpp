#include "services/common/service/service_options.h"

#include <cstdlib>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/program/command_line.h"
#include "services/common/testing/text_assertions.h"

namespace xhmap::service {
namespace {

constexpr int kUsage = 2;

// Parses 'args' as a service's command line; 'status' is std::nullopt when
// the service would go on.
CommandLine Parse(std::vector<std::string> args, std::optional<int>* status,
                  std::string* error = nullptr) {
  CLI::App app("A service.", "svc");
  CommandLine c;
  AddServiceOptions(app, "default.yaml", {{"--calibrate", "collect N frames"}}, &c);
  std::ostringstream out, err;
  *status = program::ParseArguments(app, std::move(args), out, err);
  if (error != nullptr) *error = err.str();
  return c;
}

TEST(ServiceOptionsTest, ParsesCommonFlags) {
  std::optional<int> status;
  const CommandLine c =
      Parse({"--config", "x.yaml", "--domain", "7", "--profiles", "p.xml"}, &status);
  EXPECT_EQ(status, std::nullopt);
  EXPECT_EQ(c.config_path, "x.yaml");
  EXPECT_EQ(c.domain_id, 7);
  EXPECT_EQ(c.profiles_file, "p.xml");
  EXPECT_EQ(c.extra, "");
  const CommandLine defaults = Parse({}, &status);
  EXPECT_EQ(defaults.config_path, "default.yaml");
  EXPECT_EQ(defaults.domain_id, -1);
}

TEST(ServiceOptionsTest, ExtraFlagWithOrWithoutCount) {
  std::optional<int> status;
  CommandLine c = Parse({"--calibrate", "30"}, &status);
  EXPECT_EQ(status, std::nullopt);
  EXPECT_EQ(c.extra, "--calibrate");
  EXPECT_EQ(c.extra_count, 30);
  c = Parse({"--calibrate", "--config", "x.yaml"}, &status);
  EXPECT_EQ(status, std::nullopt);
  EXPECT_EQ(c.extra, "--calibrate");
  EXPECT_EQ(c.extra_count, 0);
  EXPECT_EQ(c.config_path, "x.yaml");
  c = Parse({"--config", "x.yaml", "--calibrate"}, &status);
  EXPECT_EQ(status, std::nullopt);
  EXPECT_EQ(c.extra, "--calibrate");
}

TEST(ServiceOptionsTest, HelpNamesEveryOption) {
  CLI::App app("A service.", "svc");
  CommandLine c;
  AddServiceOptions(app, "default.yaml", {{"--calibrate", "collect N frames"}}, &c);
  std::ostringstream out, err;
  EXPECT_EQ(program::ParseArguments(app, {"--help"}, out, err), 0);
  EXPECT_TRUE(xhmap::testing::Contains(
      out.str(), {"--config", "default.yaml", "--profiles", "--domain", "--calibrate", "[N]"}))
      << out.str();
}

TEST(ServiceOptionsTest, RejectsUnknownAndBadValues) {
  std::optional<int> status;
  std::string error;
  Parse({"--bogus"}, &status, &error);
  EXPECT_EQ(status, kUsage);
  EXPECT_NE(error.find("--bogus"), std::string::npos) << error;
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--config"},
                                             {"--domain", "300"},
                                             {"--domain", "4x"},
                                             {"--calibrate", "0"},
                                             {"--calibrate", "x"}}) {
    Parse(args, &status, &error);
    EXPECT_EQ(status, kUsage) << args[0];
    EXPECT_NE(error.find(args[0]), std::string::npos) << error;
  }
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

// A namespace the ROS graph could not carry is refused when the file is read.
TEST(ServiceOptionsTest, DdsNamespaceRules) {
  const auto load = [](const std::string& ns) {
    return CreateDdsOptions(
        config::Dictionary::LoadString("dds: {namespace: '" + ns + "'}\n", "s.yaml")
            .GetDictionary("dds"));
  };
  EXPECT_EQ(load("/fleet/robot_1/").ros_namespace, "/fleet/robot_1/");
  // The node namespace "/<ns>/xhmap" may hold 256 characters: 249 for <ns>.
  EXPECT_NO_THROW(load(std::string(249, 'a')));
  for (const std::string& bad : {std::string(250, 'a'), std::string("robot-1"),
                                 std::string("1robot"), std::string("a//b"), std::string("a b")}) {
    try {
      load(bad);
      FAIL() << "accepted namespace " << bad;
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("s.yaml: dds.namespace: ", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find("ROS 2 namespace"), std::string::npos) << e.what();
    }
  }
}

TEST(ServiceOptionsTest, DdsSecuritySectionOverTheServiceDefault) {
  DdsOptions defaults;
  defaults.security.enclave = "/xhmap/camera";
  const auto none = config::Dictionary::LoadString("dds: {transport: udp}\n");
  EXPECT_EQ(CreateDdsOptions(none.GetDictionary("dds"), defaults).security.enclave,
            "/xhmap/camera");
  const auto d = config::Dictionary::LoadString(
      "dds: {security: {enclave: /robot1/camera, keystore: /etc/keys}}\n");
  const DdsOptions o = CreateDdsOptions(d.GetDictionary("dds"), defaults);
  EXPECT_EQ(o.security.enclave, "/robot1/camera");
  EXPECT_EQ(o.security.keystore, "/etc/keys");
  const auto unknown = config::Dictionary::LoadString("dds: {security: {enclave: /a, key: x}}\n");
  EXPECT_THROW(
      {
        const auto dds = unknown.GetDictionary("dds");
        CreateDdsOptions(dds, defaults);
        unknown.CheckAllKeysUsed();
      },
      config::ConfigError);
}

// Each test leaves the ROS 2 variables unset.
class ServiceEnvironmentTest : public ::testing::Test {
 protected:
  void SetUp() override { UnsetAll(); }
  void TearDown() override { UnsetAll(); }
  static void UnsetAll() {
    for (const char* name : {"ROS_DOMAIN_ID", "ROS_LOCALHOST_ONLY", "ROS_AUTOMATIC_DISCOVERY_RANGE",
                             "ROS_STATIC_PEERS", "ROS_SECURITY_ENABLE", "ROS_SECURITY_STRATEGY",
                             "ROS_SECURITY_KEYSTORE"}) {
      unsetenv(name);
    }
  }
};

TEST_F(ServiceEnvironmentTest, EnvironmentOverridesAsRos2Does) {
  setenv("ROS_DOMAIN_ID", "33", 1);
  setenv("ROS_LOCALHOST_ONLY", "1", 1);
  DdsOptions o;
  o.transport = "udp";
  const auto p = ResolveParticipantOptions(o, "n");
  EXPECT_EQ(p.domain_id, 33);
  EXPECT_EQ(p.transport_profile, "localhost");
  EXPECT_EQ(p.name, "n");
  o.domain_id = 5;
  EXPECT_EQ(ResolveParticipantOptions(o, "n").domain_id, 5);
}

TEST_F(ServiceEnvironmentTest, NothingSetKeepsTheYamlTransport) {
  DdsOptions o;
  o.transport = "discovery_client";
  o.profiles_file = "p.xml";
  const auto p = ResolveParticipantOptions(o, "n");
  EXPECT_EQ(p.domain_id, 0);
  EXPECT_EQ(p.transport_profile, "discovery_client");
  EXPECT_EQ(p.profiles_file, "p.xml");
  EXPECT_FALSE(p.discovery_off);
  EXPECT_TRUE(p.initial_peers.empty());
}

TEST_F(ServiceEnvironmentTest, RangeReplacesAndPeersAddToTheYamlTransport) {
  DdsOptions o;
  o.transport = "udp";
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "OFF", 1);
  auto p = ResolveParticipantOptions(o, "n");
  EXPECT_EQ(p.transport_profile, "localhost");
  EXPECT_TRUE(p.discovery_off);
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "SYSTEM_DEFAULT", 1);
  EXPECT_EQ(ResolveParticipantOptions(o, "n").transport_profile, "");
  unsetenv("ROS_AUTOMATIC_DISCOVERY_RANGE");
  setenv("ROS_STATIC_PEERS", "10.0.0.7", 1);
  o.transport = "localhost";
  p = ResolveParticipantOptions(o, "n");
  EXPECT_EQ(p.transport_profile, "localhost");  // SUBNET keeps the configured profile
  EXPECT_EQ(p.initial_peers, (std::vector<std::string>{"10.0.0.7", "239.255.0.1"}));
}

// Out of the box a service reaches as far as a stock ROS 2 node: Fast DDS'
// default transports, unless a variable narrows it.
TEST_F(ServiceEnvironmentTest, ShippedDefaultIsWhatRos2Uses) {
  const DdsOptions o;
  EXPECT_EQ(o.transport, "default");
  EXPECT_EQ(ResolveParticipantOptions(o, "n").transport_profile, "default");
  EXPECT_EQ(
      CreateDdsOptions(config::Dictionary::LoadString("dds: {}\n").GetDictionary("dds")).transport,
      "default");
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST", 1);
  EXPECT_EQ(ResolveParticipantOptions(o, "n").transport_profile, "localhost");
}

TEST_F(ServiceEnvironmentTest, UnusableKeystoreUnderEnforceThrows) {
  DdsOptions o;
  o.security.enclave = "/xhmap/camera";
  EXPECT_EQ(ResolveParticipantOptions(o, "n").security.enclave, "/xhmap/camera");
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  setenv("ROS_SECURITY_KEYSTORE", "/nonexistent-keystore", 1);
  EXPECT_FALSE(ResolveParticipantOptions(o, "n").security.enabled);  // Permissive
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  EXPECT_THROW(ResolveParticipantOptions(o, "n"), dds::SecurityError);
}

TEST_F(ServiceEnvironmentTest, BadDomainIdThrows) {
  setenv("ROS_DOMAIN_ID", "233", 1);
  EXPECT_THROW(ResolveParticipantOptions(DdsOptions(), "n"), std::invalid_argument);
}

}  // namespace
}  // namespace xhmap::service
