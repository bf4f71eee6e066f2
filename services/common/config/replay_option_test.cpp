#include "services/common/config/replay_option.h"

#include <gtest/gtest.h>

#include "services/common/mcap/mcap_writer.h"
#include "services/common/testing/error_of.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::config {
namespace {

using xhmap::testing::ErrorOf;

const ReplaySource kDisparity{"/stereo/disparity", "stereo_msgs/msg/DisparityImage", true};
const ReplaySource kImu{"/tilt/imu", "sensor_msgs/msg/Imu", false};

class ReplayOptionTest : public ::testing::Test {
 protected:
  ReplayOptionTest() {
    mcap::McapWriter w(dir_.File("run.mcap"), mcap::McapWriterOptions{});
    const std::uint16_t schema = w.AddSchema("stereo_msgs/msg/DisparityImage", "ros2msg", "");
    const std::uint16_t channel = w.AddChannel(schema, "/stereo/disparity", "cdr");
    const std::uint8_t byte = 0;
    w.Write(channel, 0, 1, 1, &byte, 1);
  }
  // The 'mcap' section of a file in the folder holding run.mcap.
  Dictionary Section(const std::string& body) {
    return Dictionary::LoadFile(dir_.Write("camera.yaml", "mcap: " + body + "\n"))
        .GetDictionary("mcap");
  }
  testing::TempDir dir_{"replay_option"};
};

TEST_F(ReplayOptionTest, ReadsTheKeysWithTheirDefaults) {
  const Dictionary d = Section("{path: run.mcap}");
  const mcap::ReplayOptions o = ReadReplayOptions(d, kDisparity);
  EXPECT_EQ(o.path, dir_.File("run.mcap"));  // next to the configuration file
  EXPECT_EQ(o.topic, "/stereo/disparity");
  EXPECT_DOUBLE_EQ(o.rate, 1.0);
  EXPECT_FALSE(o.loop);
  EXPECT_FALSE(o.step);
  const Dictionary all = Section("{path: run.mcap, rate: 1000, loop: true, step: true}");
  const mcap::ReplayOptions set = ReadReplayOptions(all, kDisparity);
  EXPECT_DOUBLE_EQ(set.rate, 1000.0);
  EXPECT_TRUE(set.loop);
  EXPECT_TRUE(set.step);
  all.CheckAllKeysUsed();
  EXPECT_DOUBLE_EQ(ReadReplayOptions(Section("{path: run.mcap, rate: 0}"), kDisparity).rate, 0.0);
}

TEST_F(ReplayOptionTest, RefusesRatesOutsideTheRangeAndStepWhereNotOffered) {
  EXPECT_NE(ErrorOf<ConfigError>([&] {
              ReadReplayOptions(Section("{path: run.mcap, rate: -0.01}"), kDisparity);
            }).find("mcap.rate"),
            std::string::npos);
  EXPECT_NE(ErrorOf<ConfigError>([&] {
              ReadReplayOptions(Section("{path: run.mcap, rate: 1000.5}"), kDisparity);
            }).find("mcap.rate"),
            std::string::npos);
  const Dictionary d = Section("{path: run.mcap, step: true}");
  const ReplaySource no_step{"/stereo/disparity", "stereo_msgs/msg/DisparityImage", false};
  EXPECT_NE(ErrorOf<ConfigError>([&] {
              ReadReplayOptions(d, no_step);
              d.CheckAllKeysUsed();
            }).find("step"),
            std::string::npos);
}

TEST_F(ReplayOptionTest, AMissingCorruptOrWrongTopicFileNamesTheKeyAndTheFile) {
  const std::string missing =
      ErrorOf<ConfigError>([&] { ReadReplayOptions(Section("{path: gone.mcap}"), kDisparity); });
  EXPECT_NE(missing.find("mcap.path"), std::string::npos) << missing;
  EXPECT_NE(missing.find(dir_.File("gone.mcap") + ": at byte 0: cannot open"), std::string::npos)
      << missing;
  dir_.Write("bad.mcap", "not a recording");
  const std::string corrupt =
      ErrorOf<ConfigError>([&] { ReadReplayOptions(Section("{path: bad.mcap}"), kDisparity); });
  EXPECT_NE(corrupt.find("no MCAP magic"), std::string::npos) << corrupt;
  const std::string topic = ErrorOf<ConfigError>(
      [&] { ReadReplayOptions(Section("{path: run.mcap, topic: /tilt/imu}"), kImu); });
  EXPECT_NE(topic.find("mcap.topic"), std::string::npos) << topic;
  EXPECT_NE(topic.find("has no message on topic '/tilt/imu'"), std::string::npos) << topic;
  const std::string type = ErrorOf<ConfigError>(
      [&] { ReadReplayOptions(Section("{path: run.mcap, topic: /stereo/disparity}"), kImu); });
  EXPECT_NE(type.find("expected 'sensor_msgs/msg/Imu'"), std::string::npos) << type;
  EXPECT_NE(ErrorOf<ConfigError>([&] {
              ReadReplayOptions(Section("{path: run.mcap, topic: stereo}"), kDisparity);
            }).find("not a ROS topic name"),
            std::string::npos);
}

}  // namespace
}  // namespace xhmap::config
