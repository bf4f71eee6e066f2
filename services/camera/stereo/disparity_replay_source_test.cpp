#include "services/camera/stereo/disparity_replay_source.h"

#include <fstream>
#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "services/camera/stereo/stereo_test_util.h"
#include "services/common/disparity_io/disparity_io.h"
#include "services/common/testing/temp_dir.h"
#include "services/common/testing/text_assertions.h"

namespace xhmap::stereo {
namespace {

using xhmap::testing::Contains;

constexpr double kPrecision = 1e-6;

// 8x6 disparities: 0 in the first column, else 3.25 + frame + u.
cv::Mat TestDisparity(int frame) {
  cv::Mat d(6, 8, CV_32FC1);
  for (int v = 0; v < d.rows; ++v) {
    for (int u = 0; u < d.cols; ++u) d.at<float>(v, u) = u == 0 ? 0.0f : 3.25f + frame + u;
  }
  return d;
}

class ReplayFormatTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ReplayFormatTest, ReplaysWrittenFiles) {
  const std::string extension = GetParam();
  const xhmap::testing::TempDir dir("replay");
  for (int i = 0; i < 2; ++i) {
    io::WriteDisparity(dir.File("d_" + std::to_string(i) + extension), TestDisparity(i));
  }
  DisparityReplayOptions o;
  o.files.pattern = dir.File("d_%d" + extension);
  o.rate_hz = 2.0;
  DisparityReplaySource source(o);
  StereoFrame frame;
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(source.Next(&frame));
    EXPECT_EQ(frame.index, i);
    EXPECT_NEAR(frame.time_s, i * 0.5, kPrecision);
    EXPECT_FALSE(frame.has_pair());
    ASSERT_TRUE(frame.has_disparity());
    ASSERT_EQ(frame.disparity.type(), CV_32FC1);
    // .pgm stores whole pixels (rounded), .png 1/256 px, .pfm floats.
    const double tolerance = extension == ".pgm" ? 0.5 : (extension == ".png" ? 1.0 / 256 : 1e-6);
    EXPECT_NEAR(frame.disparity.at<float>(2, 0), 0.0, kPrecision);
    EXPECT_NEAR(frame.disparity.at<float>(2, 3), 6.25 + i, tolerance);
  }
  EXPECT_FALSE(source.Next(&frame));
}

INSTANTIATE_TEST_SUITE_P(Formats, ReplayFormatTest, ::testing::Values(".pfm", ".png", ".pgm"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param + 1);
                         });

TEST(DisparityReplaySourceTest, StepFollowsTheFormat) {
  const xhmap::testing::TempDir dir("replay_step");
  io::WriteDisparity(dir.File("a.png"), TestDisparity(0));
  io::WriteDisparity(dir.File("a.pgm"), TestDisparity(0));
  io::WriteDisparity(dir.File("a.pfm"), TestDisparity(0));
  EXPECT_EQ(ResolveDisparityFormat(dir.File("a.png"), io::DisparityFormat::kAuto),
            io::DisparityFormat::kKitti16);
  EXPECT_EQ(ResolveDisparityFormat(dir.File("a.pgm"), io::DisparityFormat::kAuto),
            io::DisparityFormat::kPlain8);
  EXPECT_EQ(ResolveDisparityFormat(dir.File("a.pfm"), io::DisparityFormat::kAuto),
            io::DisparityFormat::kPfm);
  const auto step_of = [&](const std::string& file, io::DisparityFormat format) {
    DisparityReplayOptions o;
    o.files.files = {dir.File(file)};
    o.format = format;
    o.scale16 = 0.01;
    return DisparityReplaySource(o).disparity_step_px();
  };
  EXPECT_NEAR(step_of("a.png", io::DisparityFormat::kAuto), 1.0 / 256, kPrecision);
  EXPECT_NEAR(step_of("a.pgm", io::DisparityFormat::kAuto), 1.0, kPrecision);
  EXPECT_NEAR(step_of("a.pfm", io::DisparityFormat::kAuto), 1.0 / 16, kPrecision);
  EXPECT_NEAR(step_of("a.png", io::DisparityFormat::kPlain16), 0.01, kPrecision);
}

TEST(DisparityReplaySourceTest, LoopsAndRefusesMissingFiles) {
  const xhmap::testing::TempDir dir("replay_loop");
  io::WriteDisparity(dir.File("only.pfm"), TestDisparity(0));
  DisparityReplayOptions o;
  o.files.files = {dir.File("*.pfm")};
  o.loop = true;
  DisparityReplaySource source(o);
  StereoFrame frame;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(source.Next(&frame));
    EXPECT_EQ(frame.index, i);
  }
  DisparityReplayOptions missing;
  missing.files.pattern = dir.File("none_%d.pfm");
  EXPECT_THROW(DisparityReplaySource{missing}, SourceError);
  DisparityReplayOptions bad;
  bad.files.pattern = dir.File("none.pfm");
  EXPECT_EQ(FindDisparityReplayOptionsProblem(bad)->key, "pattern");
  EXPECT_THROW(DisparityReplaySource{bad}, std::invalid_argument);
}

// The SourceError message of opening and reading one file, or "".
std::string ReplayError(const std::string& path, const io::ImageSizeLimit& limit = {},
                        io::DisparityFormat format = io::DisparityFormat::kAuto) {
  DisparityReplayOptions o;
  o.files.files = {path};
  o.format = format;
  o.max_image = limit;
  try {
    DisparityReplaySource source(o);
    StereoFrame frame;
    if (!source.Next(&frame)) return "no frame";
  } catch (const SourceError& e) {
    return e.what();
  }
  return "";
}

TEST(DisparityReplaySourceTest, SizeLimitIsPinned) {
  const xhmap::testing::TempDir dir("replay_limit");
  for (const char* extension : {".pfm", ".png", ".pgm"}) {
    const auto write = [&](int width, int height) {
      const std::string path =
          dir.File(std::to_string(width) + "x" + std::to_string(height) + extension);
      io::WriteDisparity(path, cv::Mat(height, width, CV_32FC1, cv::Scalar(2.0f)));
      return path;
    };
    EXPECT_EQ(ReplayError(write(8192, 1)), "") << extension;
    EXPECT_EQ(ReplayError(write(1, 8192)), "") << extension;
    const std::string wide = write(8193, 1);
    EXPECT_TRUE(Contains(ReplayError(wide), {wide, "8193x1", "8192x8192"}));
    EXPECT_EQ(ReplayError(wide, {8193, 1}), "");
    const std::string tall = write(1, 8193);
    EXPECT_TRUE(Contains(ReplayError(tall), {tall, "1x8193", "8192x8192"}));
    EXPECT_TRUE(Contains(ReplayError(write(8, 6), {8, 5}), {"8x6", "8x5"}));
    EXPECT_TRUE(
        Contains(ReplayError(write(8, 6), {7, 6}, io::DisparityFormat::kPfm), {"8x6", "7x6"}));
  }
}

TEST(DisparityReplaySourceTest, HugeHeadersAreRefusedWhenOpening) {
  const xhmap::testing::TempDir dir("replay_headers");
  std::ofstream(dir.File("huge.png"), std::ios::binary)
      .write(
          "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x40\x00\x00"
          "\x00\x40\x00\x10\x00\x00\x00\x00\xdc\x33\x93\x1b",
          33);
  std::ofstream(dir.File("huge.pfm"), std::ios::binary) << "Pf\n65536 65536\n-1.0\n";
  for (const std::string name : {"huge.png", "huge.pfm"}) {
    DisparityReplayOptions o;
    o.files.files = {dir.File(name)};
    try {
      DisparityReplaySource source(o);
      FAIL() << name << ": opened";
    } catch (const SourceError& e) {
      EXPECT_TRUE(Contains(e.what(), {dir.File(name), "8192x8192"}));
    }
  }
  DisparityReplayOptions o;
  o.files.files = {dir.File("huge.pfm")};
  o.max_image.max_height_px = 0;
  EXPECT_EQ(FindDisparityReplayOptionsProblem(o)->key, "max_image_height");
  o.max_image = {0, 5};
  EXPECT_EQ(FindDisparityReplayOptionsProblem(o)->key, "max_image_width");
}

TEST(DisparityReplaySourceTest, ReplaysKittiGroundTruth) {
  const std::string data = testing::SharedDataDir();
  if (data.empty()) GTEST_SKIP() << "shared data folder (../shared/data) is absent";
  DisparityReplayOptions o;
  o.files.files = {data + "/kitti/000010_10_disp_noc.png"};
  DisparityReplaySource source(o);
  StereoFrame frame;
  ASSERT_TRUE(source.Next(&frame));
  EXPECT_EQ(frame.disparity.size(), cv::Size(1226, 370));
  EXPECT_NEAR(source.disparity_step_px(), 1.0 / 256, kPrecision);
  double max_value = 0.0;
  cv::minMaxLoc(frame.disparity, nullptr, &max_value);
  EXPECT_GT(max_value, 10.0);
  EXPECT_LT(max_value, 256.0);
}

}  // namespace
}  // namespace xhmap::stereo
