#include "services/obstacle/detect_recording.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/mcap/mcap_writer.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::obstacle {
namespace {

constexpr double kPrecision = 1e-6;

template <typename PubSubType>
std::vector<std::uint8_t> Serialize(typename PubSubType::type message) {
  PubSubType type;
  const std::uint32_t size = type.getSerializedSizeProvider(&message)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  EXPECT_TRUE(type.serialize(&message, &payload));
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

// A 4 x 3 frame of 10 px with one pixel of 1 px (below min_disparity 2).
stereo_msgs::msg::dds_::DisparityImage_ Frame(int sec, float focal_px) {
  stereo_msgs::msg::dds_::DisparityImage_ m;
  m.header().stamp().sec(sec);
  m.image().width(4);
  m.image().height(3);
  m.image().step(16);
  m.image().encoding("32FC1");
  std::vector<float> pixels(12, 10.0f);
  pixels[5] = 1.0f;
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(pixels.data());
  m.image().data(std::vector<std::uint8_t>(bytes, bytes + 48));
  m.f(focal_px);
  m.t(0.12f);
  m.min_disparity(2.0f);
  return m;
}

sensor_msgs::msg::dds_::Imu_ Rolled(double roll_rad, int sec) {
  sensor_msgs::msg::dds_::Imu_ m;
  m.header().stamp().sec(sec);
  m.orientation().w(std::cos(0.5 * roll_rad));
  m.orientation().x(std::sin(0.5 * roll_rad));
  return m;
}

TEST(DetectRecordingTest, TopicUnderAnyNamespace) {
  EXPECT_TRUE(IsRecordedTopic("/stereo/disparity", "/stereo/disparity"));
  EXPECT_TRUE(IsRecordedTopic("/robot1/stereo/disparity", "/stereo/disparity"));
  EXPECT_FALSE(IsRecordedTopic("/mystereo/disparity", "/stereo/disparity"));
  EXPECT_FALSE(IsRecordedTopic("stereo/disparity", "/stereo/disparity"));
  EXPECT_FALSE(IsRecordedTopic("/stereo/disparity/extra", "/stereo/disparity"));
}

TEST(DetectRecordingTest, FramesWithTheirTiltAndBadSamplesSkipped) {
  const testing::TempDir dir("detect_recording");
  const std::string path = dir.File("run.mcap");
  {
    mcap::McapWriter writer(path, mcap::McapWriterOptions());
    const std::uint16_t schema = writer.AddSchema("stereo_msgs/msg/DisparityImage", "ros2msg", "");
    const std::uint16_t imu_schema = writer.AddSchema("sensor_msgs/msg/Imu", "ros2msg", "");
    const std::uint16_t disparity = writer.AddChannel(schema, "/stereo/disparity", "cdr");
    const std::uint16_t namespaced = writer.AddChannel(schema, "/robot1/stereo/disparity", "cdr");
    const std::uint16_t imu = writer.AddChannel(imu_schema, "/tilt/imu", "cdr");
    const std::uint16_t other = writer.AddChannel(schema, "/obstacles/grid", "cdr");
    std::uint32_t sequence = 0;
    const auto write = [&](std::uint16_t channel, const std::vector<std::uint8_t>& bytes) {
      ++sequence;
      writer.Write(channel, sequence, sequence, sequence, bytes.data(), bytes.size());
    };
    write(imu, Serialize<sensor_msgs::msg::dds_::Imu_PubSubType>(Rolled(0.05, 1)));
    write(disparity, Serialize<stereo_msgs::msg::dds_::DisparityImage_PubSubType>(Frame(2, 486)));
    write(disparity, {0x00, 0x01, 0x00, 0x00, 0xff});  // not a DisparityImage
    write(disparity, Serialize<stereo_msgs::msg::dds_::DisparityImage_PubSubType>(Frame(3, 0)));
    write(other, Serialize<stereo_msgs::msg::dds_::DisparityImage_PubSubType>(Frame(4, 486)));
    write(namespaced, Serialize<stereo_msgs::msg::dds_::DisparityImage_PubSubType>(Frame(5, 500)));
    writer.Close();
  }
  RecordingFrames frames(path, -1.0, -1.0, FrameLimits(), 0.0);
  std::vector<std::pair<double, geometry::RollPitch>> tilts;
  const auto sink = [&](double s, const geometry::RollPitch& t) { tilts.emplace_back(s, t); };
  cv::Mat view;
  geometry::StereoIntrinsics g;
  double stamp = 0.0;

  ASSERT_TRUE(frames.Next(view, g, stamp, sink));
  ASSERT_EQ(tilts.size(), 1u);  // the IMU sample came before the frame
  EXPECT_NEAR(tilts[0].first, 1.0, kPrecision);
  EXPECT_NEAR(tilts[0].second.roll_rad, 0.05, kPrecision);
  EXPECT_NEAR(stamp, 2.0, kPrecision);
  EXPECT_NEAR(g.focal_px, 486.0, kPrecision);
  EXPECT_NEAR(g.cx_px, 1.5, kPrecision);  // the image centre
  ASSERT_EQ(view.size(), cv::Size(4, 3));
  EXPECT_EQ(view.at<float>(0, 0), 10.0f);
  EXPECT_EQ(view.at<float>(1, 1), 0.0f);  // below min_disparity: no match

  // The malformed and the zero-focal frames are skipped, the other topic
  // is ignored, the namespaced topic is read.
  ASSERT_TRUE(frames.Next(view, g, stamp, sink));
  EXPECT_NEAR(stamp, 5.0, kPrecision);
  EXPECT_NEAR(g.focal_px, 500.0, kPrecision);
  EXPECT_FALSE(frames.Next(view, g, stamp, sink));
  EXPECT_FALSE(frames.truncated());
  EXPECT_EQ(frames.bad(BadSample::kMalformed), 1u);
  EXPECT_EQ(frames.bad(BadSample::kGeometry), 1u);
  EXPECT_EQ(frames.bad_total(), 2u);
  EXPECT_EQ(frames.imu_samples(), 1u);
}

TEST(DetectRecordingTest, NotAnMcapFileIsAnErrorNamingIt) {
  const testing::TempDir dir("detect_recording_bad");
  const std::string path = dir.Write("run.mcap", "not a recording");
  try {
    RecordingFrames frames(path, -1.0, -1.0, FrameLimits(), 0.0);
    FAIL() << "opened";
  } catch (const mcap::McapError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace xhmap::obstacle
