#include "services/camera/stereo/video_source.h"

#include <string>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "services/camera/stereo/stereo_test_util.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::stereo {
namespace {

// A BGR frame whose left half is (10, 20, 30) and right half (200, 100, 50).
cv::Mat SideBySideFrame(int width, int height) {
  cv::Mat frame(height, width, CV_8UC3, cv::Scalar(10, 20, 30));
  frame(cv::Rect(width / 2, 0, width - width / 2, height)).setTo(cv::Scalar(200, 100, 50));
  return frame;
}

int GreyOf(int b, int g, int r) {
  cv::Mat pixel(1, 1, CV_8UC3, cv::Scalar(b, g, r));
  cv::Mat grey;
  ToGrey8(pixel, &grey);
  return grey.at<std::uint8_t>(0, 0);
}

TEST(SplitSideBySideTest, SplitsIntoGreyHalves) {
  cv::Mat left, right;
  SplitSideBySide(SideBySideFrame(16, 6), &left, &right);
  ASSERT_EQ(left.type(), CV_8UC1);
  ASSERT_EQ(right.type(), CV_8UC1);
  EXPECT_EQ(left.size(), cv::Size(8, 6));
  EXPECT_EQ(right.size(), cv::Size(8, 6));
  // BT.601 luma: 0.114 B + 0.587 G + 0.299 R.
  EXPECT_EQ(GreyOf(10, 20, 30), 22);
  EXPECT_EQ(GreyOf(200, 100, 50), 96);
  for (int v = 0; v < 6; ++v) {
    for (int u = 0; u < 8; ++u) {
      EXPECT_EQ(left.at<std::uint8_t>(v, u), 22);
      EXPECT_EQ(right.at<std::uint8_t>(v, u), 96);
    }
  }
}

TEST(SplitSideBySideTest, KeepsColumnsInOrder) {
  cv::Mat frame(2, 8, CV_8UC1);
  for (int u = 0; u < 8; ++u) frame.col(u).setTo(u * 10);
  cv::Mat left, right;
  SplitSideBySide(frame, &left, &right);
  for (int u = 0; u < 4; ++u) {
    EXPECT_EQ(left.at<std::uint8_t>(1, u), u * 10);
    EXPECT_EQ(right.at<std::uint8_t>(1, u), (u + 4) * 10);
  }
}

TEST(SplitSideBySideTest, RefusesOddOrEmptyFrames) {
  cv::Mat left, right;
  EXPECT_THROW(SplitSideBySide(SideBySideFrame(15, 6), &left, &right), SourceError);
  EXPECT_THROW(SplitSideBySide(cv::Mat(), &left, &right), SourceError);
}

TEST(ToGrey8Test, ScalesSixteenBitFrames) {
  cv::Mat grey;
  ToGrey8(cv::Mat(2, 2, CV_16UC1, cv::Scalar(256 * 77)), &grey);
  ASSERT_EQ(grey.type(), CV_8UC1);
  EXPECT_EQ(grey.at<std::uint8_t>(1, 1), 77);
  ToGrey8(cv::Mat(2, 2, CV_8UC4, cv::Scalar(10, 20, 30, 255)), &grey);
  EXPECT_EQ(grey.at<std::uint8_t>(0, 0), 22);
  EXPECT_THROW(ToGrey8(cv::Mat(2, 2, CV_32FC1), &grey), SourceError);
}

TEST(VideoSourceTest, MissingDeviceIsAClearError) {
  VideoSourceOptions o;
  o.layout = VideoLayout::kSideBySide;
  o.left_device = "/nonexistent/xhmap_video_device";
  try {
    VideoSource source(o);
    FAIL() << "expected a SourceError";
  } catch (const SourceError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("cannot open video device"), std::string::npos) << message;
    EXPECT_NE(message.find("/nonexistent/xhmap_video_device"), std::string::npos) << message;
  }
  VideoSourceOptions two;
  two.left_device = "/nonexistent/left";
  two.right_device = "/nonexistent/right";
  EXPECT_THROW(VideoSource{two}, SourceError);
}

TEST(VideoSourceOptionsTest, ProblemsNameTheKey) {
  VideoSourceOptions o;
  EXPECT_FALSE(FindVideoSourceOptionsProblem(o));
  o.right_device = o.left_device;
  EXPECT_EQ(FindVideoSourceOptionsProblem(o)->key, "right_device");
  o = VideoSourceOptions{};
  o.layout = VideoLayout::kSideBySide;
  o.width = 1279;
  EXPECT_EQ(FindVideoSourceOptionsProblem(o)->key, "width");
  o.width = 1280;
  o.fps = -1.0;
  EXPECT_EQ(FindVideoSourceOptionsProblem(o)->key, "fps");
  EXPECT_THROW(VideoSource{o}, std::invalid_argument);
}

// A side-by-side video file through the real capture path, where this
// OpenCV build can write one.
TEST(VideoSourceTest, ReadsASideBySideVideoFile) {
  const xhmap::testing::TempDir dir("video");
  const std::string path = dir.File("sbs.avi");
  {
    cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0,
                           cv::Size(64, 32), true);
    if (!writer.isOpened()) GTEST_SKIP() << "this OpenCV build cannot write MJPG AVI files";
    for (int i = 0; i < 3; ++i) writer.write(SideBySideFrame(64, 32));
  }
  VideoSourceOptions o;
  o.layout = VideoLayout::kSideBySide;
  o.left_device = path;
  VideoSource source(o);
  StereoFrame frame;
  int frames = 0;
  while (source.Next(&frame)) {
    EXPECT_EQ(frame.index, frames);
    ASSERT_EQ(frame.left.size(), cv::Size(32, 32));
    ASSERT_EQ(frame.right.size(), cv::Size(32, 32));
    // JPEG keeps flat areas within a few grey levels.
    EXPECT_NEAR(frame.left.at<std::uint8_t>(16, 8), 22, 4);
    EXPECT_NEAR(frame.right.at<std::uint8_t>(16, 24), 96, 4);
    ++frames;
  }
  EXPECT_EQ(frames, 3);
}

}  // namespace
}  // namespace xhmap::stereo
