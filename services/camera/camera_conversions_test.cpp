#include "services/camera/camera_conversions.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace xhmap::camera {
namespace {

// A 4x3 frame whose pixel (u, v) holds 10 v + u + 0.5 [px] (0 at (0, 0)).
stereo::DisparityFrame SmallFrame() {
  stereo::DisparityFrame frame;
  frame.index = 7;
  frame.time_s = 0.5;
  frame.disparity = cv::Mat(3, 4, CV_32FC1);
  for (int v = 0; v < 3; ++v) {
    for (int u = 0; u < 4; ++u) frame.disparity.at<float>(v, u) = 10.0f * v + u + 0.5f;
  }
  frame.disparity.at<float>(0, 0) = 0.0f;
  frame.camera.focal_px = 500.25;
  frame.camera.baseline_m = 0.125;
  frame.camera.width = 4;
  frame.camera.height = 3;
  frame.range = stereo::DisparityRange{2.0, 17.0, 0.0625};
  frame.valid_window = cv::Rect(1, 2, 3, 1);  // x, y, width, height
  return frame;
}

float PixelAt(const std::vector<std::uint8_t>& data, std::uint32_t step, int u, int v) {
  float value = 0.0f;
  std::memcpy(&value, data.data() + static_cast<std::size_t>(v) * step + 4u * u, sizeof value);
  return value;
}

TEST(CameraConversionsTest, FillsEveryDisparityField) {
  stereo_msgs::msg::dds_::DisparityImage_ m;
  ToDisparityImageMessage(SmallFrame(), 1700000000.25, "camera_left_optical_frame", m);

  EXPECT_EQ(m.header().stamp().sec(), 1700000000);
  EXPECT_EQ(m.header().stamp().nanosec(), 250000000u);
  EXPECT_EQ(m.header().frame_id(), "camera_left_optical_frame");
  EXPECT_EQ(m.image().header().stamp().sec(), 1700000000);
  EXPECT_EQ(m.image().header().stamp().nanosec(), 250000000u);
  EXPECT_EQ(m.image().header().frame_id(), "camera_left_optical_frame");

  EXPECT_EQ(m.image().height(), 3u);
  EXPECT_EQ(m.image().width(), 4u);
  EXPECT_EQ(m.image().encoding(), "32FC1");
  EXPECT_EQ(m.image().is_bigendian(), 0);
  EXPECT_EQ(m.image().step(), 16u);
  ASSERT_EQ(m.image().data().size(), 48u);

  EXPECT_EQ(m.f(), 500.25f);
  EXPECT_EQ(m.t(), 0.125f);
  EXPECT_EQ(m.min_disparity(), 2.0f);
  EXPECT_EQ(m.max_disparity(), 17.0f);
  EXPECT_EQ(m.delta_d(), 0.0625f);

  EXPECT_EQ(m.valid_window().x_offset(), 1u);
  EXPECT_EQ(m.valid_window().y_offset(), 2u);
  EXPECT_EQ(m.valid_window().width(), 3u);
  EXPECT_EQ(m.valid_window().height(), 1u);
  EXPECT_FALSE(m.valid_window().do_rectify());
}

TEST(CameraConversionsTest, CopiesPixelBytesLittleEndianRowMajor) {
  stereo_msgs::msg::dds_::DisparityImage_ m;
  ToDisparityImageMessage(SmallFrame(), 0.0, "camera_left_optical_frame", m);
  const auto& data = m.image().data();
  ASSERT_EQ(data.size(), 48u);
  // 12.5f = 0x41480000, stored low byte first at (u=2, v=1): offset 16 + 8.
  EXPECT_EQ(data[24], 0x00);
  EXPECT_EQ(data[25], 0x00);
  EXPECT_EQ(data[26], 0x48);
  EXPECT_EQ(data[27], 0x41);
  EXPECT_EQ(PixelAt(data, 16, 0, 0), 0.0f);
  for (int v = 0; v < 3; ++v) {
    for (int u = 0; u < 4; ++u) {
      if (u == 0 && v == 0) continue;
      EXPECT_EQ(PixelAt(data, 16, u, v), 10.0f * v + u + 0.5f) << "u=" << u << " v=" << v;
    }
  }
}

TEST(CameraConversionsTest, PacksRowsOfAView) {
  // A 2x2 view into a 4x3 image: its rows are 16 bytes apart in memory but
  // must be 8 bytes apart in the message.
  stereo::DisparityFrame frame = SmallFrame();
  frame.disparity = frame.disparity(cv::Rect(1, 1, 2, 2));
  ASSERT_FALSE(frame.disparity.isContinuous());
  stereo_msgs::msg::dds_::DisparityImage_ m;
  ToDisparityImageMessage(frame, 0.0, "cam", m);
  EXPECT_EQ(m.image().width(), 2u);
  EXPECT_EQ(m.image().height(), 2u);
  EXPECT_EQ(m.image().step(), 8u);
  ASSERT_EQ(m.image().data().size(), 16u);
  EXPECT_EQ(PixelAt(m.image().data(), 8, 0, 0), 11.5f);
  EXPECT_EQ(PixelAt(m.image().data(), 8, 1, 0), 12.5f);
  EXPECT_EQ(PixelAt(m.image().data(), 8, 0, 1), 21.5f);
  EXPECT_EQ(PixelAt(m.image().data(), 8, 1, 1), 22.5f);
}

TEST(CameraConversionsTest, ReusesThePixelBufferForFramesOfOneSize) {
  stereo_msgs::msg::dds_::DisparityImage_ m;
  stereo::DisparityFrame frame = SmallFrame();
  ToDisparityImageMessage(frame, 1.0, "camera_left_optical_frame", m);
  const std::uint8_t* first = m.image().data().data();
  frame.disparity.at<float>(2, 3) = 99.0f;
  ToDisparityImageMessage(frame, 2.0, "camera_left_optical_frame", m);
  EXPECT_EQ(m.image().data().data(), first);
  EXPECT_EQ(PixelAt(m.image().data(), 16, 3, 2), 99.0f);
  EXPECT_EQ(m.header().stamp().sec(), 2);
}

TEST(CameraConversionsTest, RefusesADisparityThatIsNotFloat) {
  stereo::DisparityFrame frame = SmallFrame();
  frame.disparity = cv::Mat(3, 4, CV_16SC1, cv::Scalar(16));
  stereo_msgs::msg::dds_::DisparityImage_ m;
  EXPECT_THROW(ToDisparityImageMessage(frame, 0.0, "camera_left_optical_frame", m),
               std::invalid_argument);
}

TEST(CameraConversionsTest, FillsAMonoImage) {
  cv::Mat left(2, 3, CV_8UC1);
  for (int v = 0; v < 2; ++v) {
    for (int u = 0; u < 3; ++u) left.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(v * 3 + u);
  }
  std_msgs::msg::dds_::Header_ header;
  header.stamp().sec(5);
  header.stamp().nanosec(6u);
  header.frame_id("camera_left_optical_frame");
  sensor_msgs::msg::dds_::Image_ image;
  ToMonoImageMessage(left, header, image);
  EXPECT_EQ(image.header().stamp().sec(), 5);
  EXPECT_EQ(image.header().stamp().nanosec(), 6u);
  EXPECT_EQ(image.header().frame_id(), "camera_left_optical_frame");
  EXPECT_EQ(image.height(), 2u);
  EXPECT_EQ(image.width(), 3u);
  EXPECT_EQ(image.encoding(), "mono8");
  EXPECT_EQ(image.is_bigendian(), 0);
  EXPECT_EQ(image.step(), 3u);
  EXPECT_EQ(image.data(), (std::vector<std::uint8_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_THROW(ToMonoImageMessage(cv::Mat(2, 3, CV_8UC3), header, image), std::invalid_argument);
}

// The tf tree a late joiner gets: base -> camera at the mounting, camera ->
// optical with the REP-103 rotation, both stamped alike.
TEST(CameraConversionsTest, StaticTransformsFollowTheMounting) {
  CameraFrames frames;
  frames.base = "robot1/base_link";
  const double pitch = 0.1;
  tf2_msgs::msg::dds_::TFMessage_ m;
  ToStaticTransformsMessage(frames, {0.6, pitch, 0.0}, 1700000000.5, m);
  ASSERT_EQ(m.transforms().size(), 2u);
  const auto& mount = m.transforms()[0];
  EXPECT_EQ(mount.header().frame_id(), "robot1/base_link");
  EXPECT_EQ(mount.child_frame_id(), "camera_link");
  EXPECT_EQ(mount.header().stamp().sec(), 1700000000);
  EXPECT_EQ(mount.header().stamp().nanosec(), 500000000u);
  EXPECT_EQ(mount.transform().translation().x(), 0.0);
  EXPECT_EQ(mount.transform().translation().y(), 0.0);
  EXPECT_DOUBLE_EQ(mount.transform().translation().z(), 0.6);
  // Nose down is a positive rotation about y.
  EXPECT_NEAR(mount.transform().rotation().x(), 0.0, 1e-15);
  EXPECT_NEAR(mount.transform().rotation().y(), std::sin(pitch / 2), 1e-15);
  EXPECT_NEAR(mount.transform().rotation().z(), 0.0, 1e-15);
  EXPECT_NEAR(mount.transform().rotation().w(), std::cos(pitch / 2), 1e-15);

  const auto& optical = m.transforms()[1];
  EXPECT_EQ(optical.header().frame_id(), "camera_link");
  EXPECT_EQ(optical.child_frame_id(), "camera_left_optical_frame");
  EXPECT_EQ(optical.header().stamp().sec(), 1700000000);
  EXPECT_EQ(optical.transform().translation().z(), 0.0);
  const auto& q = optical.transform().rotation();
  EXPECT_NEAR(q.x(), -0.5, 1e-15);
  EXPECT_NEAR(q.y(), 0.5, 1e-15);
  EXPECT_NEAR(q.z(), -0.5, 1e-15);
  EXPECT_NEAR(q.w(), 0.5, 1e-15);
}

}  // namespace
}  // namespace xhmap::camera
