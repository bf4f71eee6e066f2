#include "services/camera/stereo/image_pair_source.h"

#include <fstream>
#include <initializer_list>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/camera/stereo/stereo_test_util.h"
#include "services/common/testing/temp_dir.h"
#include "services/common/testing/text_assertions.h"

namespace xhmap::stereo {
namespace {

using xhmap::testing::Contains;

constexpr double kPrecision = 1e-12;

class ImagePairSourceTest : public ::testing::Test {
 protected:
  // Writes pairs 10..12; left image i is filled with i, right with 100 + i.
  void SetUp() override {
    for (int i = 10; i <= 12; ++i) {
      cv::imwrite(dir_.File("left_" + std::to_string(i) + ".png"),
                  cv::Mat(48, 64, CV_8UC1, cv::Scalar(i)));
      cv::imwrite(dir_.File("right_" + std::to_string(i) + ".png"),
                  cv::Mat(48, 64, CV_8UC1, cv::Scalar(100 + i)));
    }
  }

  ImagePairSourceOptions PatternOptions() const {
    ImagePairSourceOptions o;
    o.left.pattern = dir_.File("left_%d.png");
    o.right.pattern = dir_.File("right_%d.png");
    o.left.start_index = o.right.start_index = 10;
    o.rate_hz = 4.0;
    return o;
  }

  xhmap::testing::TempDir dir_{"pairs"};
};

TEST_F(ImagePairSourceTest, ReadsPatternPairsUntilTheEnd) {
  ImagePairSource source(PatternOptions());
  StereoFrame frame;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(source.Next(&frame));
    EXPECT_EQ(frame.index, i);
    EXPECT_NEAR(frame.time_s, i / 4.0, kPrecision);
    ASSERT_EQ(frame.left.type(), CV_8UC1);
    EXPECT_EQ(frame.left.at<std::uint8_t>(5, 5), 10 + i);
    EXPECT_EQ(frame.right.at<std::uint8_t>(5, 5), 110 + i);
    EXPECT_FALSE(frame.has_disparity());
  }
  EXPECT_FALSE(source.Next(&frame));
}

TEST_F(ImagePairSourceTest, LoopsWithIncreasingIndexAndTime) {
  ImagePairSourceOptions o = PatternOptions();
  o.loop = true;
  ImagePairSource source(o);
  StereoFrame frame;
  for (int i = 0; i < 7; ++i) {
    ASSERT_TRUE(source.Next(&frame));
    EXPECT_EQ(frame.index, i);
    EXPECT_NEAR(frame.time_s, i / 4.0, kPrecision);
    EXPECT_EQ(frame.left.at<std::uint8_t>(0, 0), 10 + i % 3);
  }
}

TEST_F(ImagePairSourceTest, ReadsGlobbedListsSortedByName) {
  ImagePairSourceOptions o;
  o.left.files = {dir_.File("left_*.png")};
  o.right.files = {dir_.File("right_*.png")};
  ImagePairSource source(o);
  StereoFrame frame;
  ASSERT_TRUE(source.Next(&frame));
  EXPECT_EQ(frame.left.at<std::uint8_t>(0, 0), 10);
  ASSERT_TRUE(source.Next(&frame));
  ASSERT_TRUE(source.Next(&frame));
  EXPECT_EQ(frame.right.at<std::uint8_t>(0, 0), 112);
  EXPECT_FALSE(source.Next(&frame));
}

TEST_F(ImagePairSourceTest, RefusesMismatchedOrMissingFiles) {
  ImagePairSourceOptions lists;
  lists.left.files = {dir_.File("left_*.png")};
  lists.right.files = {dir_.File("right_10.png")};
  EXPECT_THROW(ImagePairSource{lists}, SourceError);

  ImagePairSourceOptions absent = PatternOptions();
  absent.left.start_index = absent.right.start_index = 50;
  EXPECT_THROW(ImagePairSource{absent}, SourceError);

  cv::imwrite(dir_.File("left_13.png"), cv::Mat(48, 64, CV_8UC1, cv::Scalar(13)));
  ImagePairSource unpaired(PatternOptions());
  StereoFrame frame;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(unpaired.Next(&frame));
  EXPECT_THROW(unpaired.Next(&frame), SourceError);  // left_13 without right_13

  cv::imwrite(dir_.File("right_11.png"), cv::Mat(40, 64, CV_8UC1, cv::Scalar(0)));
  ImagePairSource sizes(PatternOptions());
  ASSERT_TRUE(sizes.Next(&frame));
  EXPECT_THROW(sizes.Next(&frame), SourceError);  // right_11 has another size
}

// The SourceError message of the first Next() of a source over one pair,
// or "" when the pair is read.
std::string FirstPairError(const std::string& left, const std::string& right,
                           const io::ImageSizeLimit& limit = {}) {
  ImagePairSourceOptions o;
  o.left.files = {left};
  o.right.files = {right};
  o.max_image = limit;
  try {
    ImagePairSource source(o);
    StereoFrame frame;
    if (!source.Next(&frame)) return "no frame";
  } catch (const SourceError& e) {
    return e.what();
  }
  return "";
}

TEST(ImagePairSourceLimitTest, SizeLimitIsPinned) {
  const xhmap::testing::TempDir dir("pairs_limit");
  const auto pair = [&](int width, int height) {
    const std::string stem = std::to_string(width) + "x" + std::to_string(height);
    cv::imwrite(dir.File("l_" + stem + ".png"), cv::Mat(height, width, CV_8UC1, cv::Scalar(1)));
    cv::imwrite(dir.File("r_" + stem + ".png"), cv::Mat(height, width, CV_8UC1, cv::Scalar(2)));
    return std::make_pair(dir.File("l_" + stem + ".png"), dir.File("r_" + stem + ".png"));
  };
  for (const auto& [width, height] : {std::pair{8192, 1}, std::pair{1, 8192}}) {
    const auto [l, r] = pair(width, height);
    EXPECT_EQ(FirstPairError(l, r), "");
  }
  for (const auto& [width, height] : {std::pair{8193, 1}, std::pair{1, 8193}}) {
    const auto [l, r] = pair(width, height);
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    EXPECT_TRUE(Contains(FirstPairError(l, r), {l, size, "8192x8192"}));
    EXPECT_EQ(FirstPairError(l, r, {8193, 8193}), "");
  }
  const auto [l, r] = pair(64, 48);
  EXPECT_EQ(FirstPairError(l, r, {64, 48}), "");
  EXPECT_TRUE(Contains(FirstPairError(l, r, {63, 48}), {l, "64x48", "63x48"}));
  EXPECT_TRUE(Contains(FirstPairError(l, r, {64, 47}), {l, "64x48", "64x47"}));
}

TEST(ImagePairSourceLimitTest, HugeOrUncheckableHeadersAreRefusedBeforeDecoding) {
  const xhmap::testing::TempDir dir("pairs_headers");
  cv::imwrite(dir.File("right.png"), cv::Mat(4, 4, CV_8UC1, cv::Scalar(2)));
  // Signature and IHDR of a 16384x16384 16-bit grey PNG, nothing after.
  std::ofstream(dir.File("huge.png"), std::ios::binary)
      .write(
          "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x40\x00\x00"
          "\x00\x40\x00\x10\x00\x00\x00\x00\xdc\x33\x93\x1b",
          33);
  EXPECT_TRUE(Contains(FirstPairError(dir.File("huge.png"), dir.File("right.png")),
                       {dir.File("huge.png"), "16384x16384", "8192x8192"}));
  // TIFF: its size is not checked, so it is not decoded.
  std::ofstream(dir.File("left.tiff"), std::ios::binary) << "II*" << std::string(32, '\0');
  EXPECT_TRUE(Contains(FirstPairError(dir.File("left.tiff"), dir.File("right.png")),
                       {dir.File("left.tiff"), "cannot be checked before decoding"}));
  std::ofstream(dir.File("text.png")) << "not an image";
  EXPECT_TRUE(Contains(FirstPairError(dir.File("right.png"), dir.File("text.png")),
                       {dir.File("text.png"), "not a PNG"}));
  // A PGM shorter than its header says.
  std::ofstream(dir.File("short.pgm"), std::ios::binary) << "P5\n4 4\n255\n" << std::string(3, 'x');
  EXPECT_TRUE(Contains(FirstPairError(dir.File("short.pgm"), dir.File("right.png")),
                       {dir.File("short.pgm"), "truncated"}));
}

TEST(ImagePairSourceLimitTest, ReadsEveryCheckedFormat) {
  const xhmap::testing::TempDir dir("pairs_formats");
  for (const char* extension : {".png", ".jpg", ".bmp", ".pgm", ".ppm"}) {
    const bool grey = std::string(extension) == ".pgm";
    const cv::Mat image(6, 10, grey ? CV_8UC1 : CV_8UC3, cv::Scalar(40, 80, 120));
    ASSERT_TRUE(cv::imwrite(dir.File(std::string("l") + extension), image)) << extension;
    ASSERT_TRUE(cv::imwrite(dir.File(std::string("r") + extension), image));
    ImagePairSourceOptions o;
    o.left.files = {dir.File(std::string("l") + extension)};
    o.right.files = {dir.File(std::string("r") + extension)};
    ImagePairSource source(o);
    StereoFrame frame;
    ASSERT_TRUE(source.Next(&frame)) << extension;
    EXPECT_EQ(frame.left.size(), cv::Size(10, 6)) << extension;
    EXPECT_EQ(frame.left.type(), CV_8UC1) << extension;
  }
}

TEST(ImagePairSourceOptionsTest, ProblemsNameTheKey) {
  ImagePairSourceOptions o;
  o.left.pattern = "l_%d.png";
  o.right.pattern = "r_%d.png";
  EXPECT_FALSE(FindImagePairSourceOptionsProblem(o));
  o.rate_hz = 0.0;
  EXPECT_EQ(FindImagePairSourceOptionsProblem(o)->key, "rate_hz");
  o.rate_hz = 10.0;
  o.right.pattern = "r.png";
  EXPECT_EQ(FindImagePairSourceOptionsProblem(o)->key, "right.pattern");
  o.right.pattern.clear();
  o.right.files = {"r.png"};
  EXPECT_EQ(FindImagePairSourceOptionsProblem(o)->key, "right");
  EXPECT_THROW(ImagePairSource{o}, std::invalid_argument);
  o.right.files.clear();
  o.right.pattern = "r_%d.png";
  o.max_image.max_width_px = 0;
  EXPECT_EQ(FindImagePairSourceOptionsProblem(o)->key, "max_image_width");
  o.max_image.max_width_px = 1;
  o.max_image.max_height_px = 0;
  EXPECT_EQ(FindImagePairSourceOptionsProblem(o)->key, "max_image_height");
  o.max_image.max_height_px = 1;
  EXPECT_FALSE(FindImagePairSourceOptionsProblem(o));
}

}  // namespace
}  // namespace xhmap::stereo
