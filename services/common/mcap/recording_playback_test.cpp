#include "services/common/mcap/recording_playback.h"

#include <unistd.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/mcap/mcap_writer.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::mcap {
namespace {

constexpr double kPrecision_s = 1e-6;
constexpr std::uint64_t kSecond_ns = 1000000000;

// /tilt/imu at 10.0 s (the file's first message), /stereo/disparity at
// 10.5 s and 11.0 s, /tilt/imu at 11.2 s.
std::string WriteRecording(const testing::TempDir& dir, const std::string& name = "r.mcap") {
  const std::string path = dir.File(name);
  McapWriter w(path, McapWriterOptions{});
  const std::uint16_t imu = w.AddSchema("sensor_msgs/msg/Imu", "ros2msg", "");
  const std::uint16_t disparity = w.AddSchema("stereo_msgs/msg/DisparityImage", "ros2msg", "");
  const std::uint16_t a = w.AddChannel(imu, "/tilt/imu", "cdr");
  const std::uint16_t b = w.AddChannel(disparity, "/stereo/disparity", "cdr");
  const std::uint8_t byte = 1;
  w.Write(a, 0, 10 * kSecond_ns, 0, &byte, 1);
  w.Write(b, 0, 10 * kSecond_ns + kSecond_ns / 2, 0, &byte, 1);
  w.Write(b, 1, 11 * kSecond_ns, 0, &byte, 1);
  w.Write(a, 1, 11 * kSecond_ns + kSecond_ns / 5, 0, &byte, 1);
  w.Close();
  return path;
}

std::vector<double> DueTimes(RecordingPlayback& playback, int at_most, double now_s = 0.0) {
  std::vector<double> due_s;
  DueMessage due;
  while (static_cast<int>(due_s.size()) < at_most && playback.Next(now_s, due)) {
    due_s.push_back(due.due_s);
  }
  return due_s;
}

TEST(ReplayStartTest, IsTheNextWholeSecondHalfASecondAway) {
  EXPECT_DOUBLE_EQ(ReplayStart(100.0), 101.0);
  EXPECT_DOUBLE_EQ(ReplayStart(100.5), 101.0);  // just inside the half second
  EXPECT_DOUBLE_EQ(ReplayStart(100.51), 102.0);
  // Two services ready in the same half second start together.
  EXPECT_DOUBLE_EQ(ReplayStart(1765000000.05), ReplayStart(1765000000.45));
}

TEST(RecordingPlaybackTest, PlaysItsTopicOnTheFilesClock) {
  testing::TempDir dir("playback");
  ReplayOptions options;
  options.path = WriteRecording(dir);
  options.topic = "/stereo/disparity";
  for (const auto& [rate, first, second] : std::vector<std::tuple<double, double, double>>{
           {1.0, 100.5, 101.0}, {2.0, 100.25, 100.5}, {0.0, 100.0, 100.0}}) {
    options.rate = rate;
    RecordingPlayback playback(options);
    playback.Start(100.0);
    const std::vector<double> due_s = DueTimes(playback, 10);
    ASSERT_EQ(due_s.size(), 2u) << "rate " << rate;
    EXPECT_NEAR(due_s[0], first, kPrecision_s) << "rate " << rate;
    EXPECT_NEAR(due_s[1], second, kPrecision_s) << "rate " << rate;
    EXPECT_EQ(playback.played(), 2u);
    EXPECT_FALSE(playback.truncated());
    EXPECT_DOUBLE_EQ(playback.progress(), playback.reader().position() /
                                              static_cast<double>(playback.reader().file_size()));
  }
  // The tilt topic on the same clock: its first message is the origin.
  options.topic = "/tilt/imu";
  options.rate = 1.0;
  RecordingPlayback tilt(options);
  tilt.Start(100.0);
  const std::vector<double> due_s = DueTimes(tilt, 10);
  ASSERT_EQ(due_s.size(), 2u);
  EXPECT_NEAR(due_s[0], 100.0, kPrecision_s);
  EXPECT_NEAR(due_s[1], 101.2, kPrecision_s);
}

TEST(RecordingPlaybackTest, ALoopStartsEachPassAtTheNextStart) {
  testing::TempDir dir("playback");
  ReplayOptions options;
  options.path = WriteRecording(dir);
  options.topic = "/stereo/disparity";
  options.loop = true;
  RecordingPlayback playback(options);
  playback.Start(100.0);
  DueMessage due;
  ASSERT_TRUE(playback.Next(100.0, due));
  ASSERT_TRUE(playback.Next(100.6, due));
  EXPECT_EQ(due.pass, 0u);
  ASSERT_TRUE(playback.Next(101.2, due));  // the end: a new pass starts at 102
  EXPECT_EQ(due.pass, 1u);
  EXPECT_NEAR(due.due_s, 102.5, kPrecision_s);
  EXPECT_EQ(playback.played(), 3u);

  options.topic = "/absent";
  RecordingPlayback nothing(options);
  nothing.Start(100.0);
  EXPECT_FALSE(nothing.Next(100.0, due));  // no endless loop over nothing
}

TEST(RecordingPlaybackTest, ACutFilePlaysItsCompleteMessagesAndSaysSo) {
  testing::TempDir dir("playback");
  ReplayOptions options;
  options.path = WriteRecording(dir);
  options.topic = "/stereo/disparity";
  // The summary and the Data End gone, the one chunk too: nothing is left.
  ASSERT_EQ(truncate(options.path.c_str(), 60), 0);
  RecordingPlayback playback(options);
  playback.Start(100.0);
  EXPECT_TRUE(DueTimes(playback, 10).empty());
  EXPECT_TRUE(playback.truncated());
  EXPECT_NE(playback.truncation().find("truncated"), std::string::npos) << playback.truncation();
}

TEST(FindReplayProblemTest, NamesTheFileTheTopicAndWhatItHas) {
  testing::TempDir dir("playback");
  const std::string path = WriteRecording(dir);
  EXPECT_EQ(FindReplayProblem(path, "/stereo/disparity", "stereo_msgs/msg/DisparityImage"), "");
  const std::string absent = FindReplayProblem(path, "/camera/disparity", "x");
  EXPECT_NE(absent.find("'" + path + "' has no message on topic '/camera/disparity'"),
            std::string::npos)
      << absent;
  EXPECT_NE(absent.find("/stereo/disparity, /tilt/imu"), std::string::npos) << absent;
  const std::string wrong_type = FindReplayProblem(path, "/tilt/imu", "nav_msgs/msg/OccupancyGrid");
  EXPECT_NE(wrong_type.find("holds 'sensor_msgs/msg/Imu'"), std::string::npos) << wrong_type;
  EXPECT_THROW(FindReplayProblem(dir.File("none.mcap"), "/tilt/imu", "x"), McapError);
}

}  // namespace
}  // namespace xhmap::mcap
