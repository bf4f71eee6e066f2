#include "services/camera/stereo/image_pair_source.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/camera/stereo/stereo_test_util.h"

namespace xhmap::stereo {
namespace {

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

  testing::TempDir dir_{"pairs"};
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
}

}  // namespace
}  // namespace xhmap::stereo
