#include "services/common/service/service_main.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "services/common/testing/temp_dir.h"

namespace xhmap::service {
namespace {

// Runs ServiceMain on a configuration with only a dds: section and the
// given 'run'. Each call writes its own folder: ctest runs these tests as
// concurrent processes, and one shared file was removed under another.
template <typename Run>
int RunService(Run run, const std::string& dds = "{transport: localhost}") {
  const xhmap::testing::TempDir folder("service_main_test");
  const std::string path = folder.Write("service.yaml", "dds: " + dds + "\n");
  const std::string config_flag = "--config";
  std::string program = "xhmap-test", flag = config_flag, value = path;
  char* argv[] = {program.data(), flag.data(), value.data(), nullptr};
  const ServiceMainSpec spec{"xhmap-test", "usage: xhmap-test\n", "unused.yaml", {}};
  const int status = ServiceMain(
      3, argv, spec, [](const config::Dictionary&, const CommandLine&) { return 0; },
      [&run](const DdsOptions&, int, const CommandLine&, dds::StopSignal&) { return run(); });
  return status;
}

TEST(ServiceMainTest, ReturnsWhatRunReturns) {
  EXPECT_EQ(RunService([] { return 0; }), 0);
  EXPECT_EQ(RunService([] { return 7; }), 7);
}

TEST(ServiceMainTest, AStdExceptionFromRunIsStatus1) {
  EXPECT_EQ(RunService([]() -> int { throw std::runtime_error("boom"); }), 1);
}

TEST(ServiceMainTest, AnythingElseThatEscapesIsStatus1TooNotAnAbort) {
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunService([]() -> int { throw 42; }), 1);
  const std::string error = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(error.find("xhmap-test: unexpected error"), std::string::npos) << error;
}

TEST(ServiceMainTest, BadRosDomainIdIsStatus2BeforeRun) {
  setenv("ROS_DOMAIN_ID", "233", 1);
  bool ran = false;
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunService([&ran] {
              ran = true;
              return 0;
            }),
            2);
  const std::string error = ::testing::internal::GetCapturedStderr();
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_FALSE(ran);
  EXPECT_NE(error.find("xhmap-test: ROS_DOMAIN_ID: got '233', expected an integer in [0, 232]"),
            std::string::npos)
      << error;
}

TEST(ServiceMainTest, BadNamespaceIsStatus2BeforeRun) {
  bool ran = false;
  const auto run = [&ran] {
    ran = true;
    return 0;
  };
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunService(run, "{transport: localhost, namespace: robot-1}"), 2);
  const std::string error = ::testing::internal::GetCapturedStderr();
  EXPECT_FALSE(ran);
  EXPECT_NE(error.find("dds.namespace: node namespace '/robot-1/xhmap'"), std::string::npos)
      << error;
  EXPECT_EQ(RunService(run, "{transport: localhost, namespace: /robot_1}"), 0);
  EXPECT_TRUE(ran);
}

TEST(ServiceMainTest, UnusableKeystoreUnderEnforceIsStatus2BeforeRun) {
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  setenv("ROS_SECURITY_KEYSTORE", "/nonexistent-keystore", 1);
  bool ran = false;
  ::testing::internal::CaptureStderr();
  const int status = RunService([&ran] {
    ran = true;
    return 0;
  });
  const std::string error = ::testing::internal::GetCapturedStderr();
  // Permissive: the service runs.
  setenv("ROS_SECURITY_STRATEGY", "Permissive", 1);
  EXPECT_EQ(RunService([] { return 0; }), 0);
  for (const char* name : {"ROS_SECURITY_ENABLE", "ROS_SECURITY_STRATEGY", "ROS_SECURITY_KEYSTORE"})
    unsetenv(name);
  EXPECT_EQ(status, 2);
  EXPECT_FALSE(ran);
  EXPECT_NE(error.find("'/nonexistent-keystore/enclaves' does not exist"), std::string::npos)
      << error;
}

TEST(ServiceMainTest, WhatRclWarnsAboutIsSaidOnce) {
  setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "nearby", 1);
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunService([] { return 0; }), 0);
  const std::string error = ::testing::internal::GetCapturedStderr();
  unsetenv("ROS_AUTOMATIC_DISCOVERY_RANGE");
  const std::string expected =
      "xhmap-test: warning: ROS_AUTOMATIC_DISCOVERY_RANGE: got 'nearby', expected OFF, "
      "LOCALHOST, SUBNET or SYSTEM_DEFAULT; using LOCALHOST as rcl does\n";
  EXPECT_EQ(error, expected);
}

}  // namespace
}  // namespace xhmap::service
