#include "services/camera/stereo/stereo_matcher.h"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "services/camera/scene/scene.h"
#include "services/camera/stereo/stereo_test_util.h"

namespace xhmap::stereo {
namespace {

constexpr double kPrecision = 1e-6;

// A rectified pair of a fronto-parallel plane: right(u - d) = left(u).
void ShiftedPair(cv::Size size, int shift_px, cv::Mat* left, cv::Mat* right) {
  const cv::Mat texture = testing::RandomImage({size.width + shift_px, size.height}, 7);
  *left = texture(cv::Rect(0, 0, size.width, size.height)).clone();
  *right = texture(cv::Rect(shift_px, 0, size.width, size.height)).clone();
}

// Median and share of pixels inside 'window' holding a disparity.
std::pair<double, double> MedianAndFill(const cv::Mat& disparity, cv::Rect window) {
  std::vector<float> values;
  for (int v = window.y; v < window.y + window.height; ++v) {
    for (int u = window.x; u < window.x + window.width; ++u) {
      const float d = disparity.at<float>(v, u);
      if (d > 0.0f) values.push_back(d);
    }
  }
  if (values.empty()) return {0.0, 0.0};
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return {values[values.size() / 2], double(values.size()) / window.area()};
}

TEST(MatcherOptionsTest, DefaultsAreValidForBothAlgorithms) {
  MatcherOptions o;
  EXPECT_FALSE(FindMatcherOptionsProblem(o));
  o.algorithm = MatcherAlgorithm::kSemiGlobal;
  o.block_size = 5;
  EXPECT_FALSE(FindMatcherOptionsProblem(o));
}

// Each change to the default options and the field the problem names ("" for
// none).
TEST(MatcherOptionsTest, ProblemsNameTheField) {
  using Change = void (*)(MatcherOptions&);
  const std::pair<Change, const char*> cases[] = {
      {[](MatcherOptions& o) { o.num_disparities = 40; }, "num_disparities"},
      {[](MatcherOptions& o) { o.num_disparities = 0; }, "num_disparities"},
      {[](MatcherOptions& o) { o.block_size = 14; }, "block_size"},
      {[](MatcherOptions& o) { o.block_size = 3; }, "block_size"},  // below StereoBM's 5
      {[](MatcherOptions& o) {
         o.algorithm = MatcherAlgorithm::kSemiGlobal;  // SGBM accepts 3
         o.block_size = 3;
       },
       ""},
      {[](MatcherOptions& o) {
         o.algorithm = MatcherAlgorithm::kSemiGlobal;
         o.block_size = 257;
       },
       "block_size"},
      {[](MatcherOptions& o) { o.min_disparity = -1; }, "min_disparity"},
      {[](MatcherOptions& o) { o.uniqueness_ratio = 101; }, "uniqueness_ratio"},
      {[](MatcherOptions& o) { o.pre_filter_cap = 64; }, "pre_filter_cap"},
      {[](MatcherOptions& o) { o.pre_filter_size = 4; }, "pre_filter_size"},
      {[](MatcherOptions& o) { o.disp12_max_diff_px = -2; }, "disp12_max_diff_px"},
      {[](MatcherOptions& o) {
         o.algorithm = MatcherAlgorithm::kSemiGlobal;
         o.block_size = 5;
         o.p1 = 200;
         o.p2 = 100;
       },
       "p2"},
      {[](MatcherOptions& o) {
         o.algorithm = MatcherAlgorithm::kSemiGlobal;
         o.block_size = 5;
         o.p1 = 200;
         o.p2 = 0;  // 32 * 25 = 800 > 200
       },
       ""},
  };
  for (std::size_t i = 0; i < std::size(cases); ++i) {
    MatcherOptions o;
    cases[i].first(o);
    const auto problem = FindMatcherOptionsProblem(o);
    EXPECT_EQ(problem ? problem->key : std::string(), cases[i].second) << "case " << i;
  }
  MatcherOptions o;
  o.num_disparities = 20;
  EXPECT_THROW(StereoMatcher{o}, std::invalid_argument);
}

TEST(MatcherOptionsTest, SgbmPenaltiesDefaultToTheUsualMultiples) {
  MatcherOptions o;
  o.block_size = 5;
  EXPECT_EQ(EffectiveP1(o), 8 * 25);
  EXPECT_EQ(EffectiveP2(o), 32 * 25);
  o.p1 = 10;
  o.p2 = 90;
  EXPECT_EQ(EffectiveP1(o), 10);
  EXPECT_EQ(EffectiveP2(o), 90);
}

TEST(ValidWindowTest, MatchesTheSearchRangeAndBlock) {
  MatcherOptions o;  // min 0, 64 disparities, block 15
  const cv::Rect w = ValidWindow({640, 480}, o);
  EXPECT_EQ(w, cv::Rect(70, 7, 563, 466));  // columns [63 + 7, 640 - 7), rows [7, 473)
  EXPECT_EQ(w, cv::getValidDisparityROI(cv::Rect(0, 0, 640, 480), cv::Rect(0, 0, 640, 480),
                                        o.min_disparity, o.num_disparities, o.block_size));
  o.min_disparity = 4;
  o.num_disparities = 32;
  o.block_size = 9;
  EXPECT_EQ(ValidWindow({640, 480}, o), cv::Rect(39, 4, 597, 472));
  EXPECT_TRUE(ValidWindow({70, 480}, MatcherOptions{}).empty());
}

TEST(DisparityRangeTest, StatesWhatDisparityImageCarries) {
  MatcherOptions o;
  o.min_disparity = 2;
  o.num_disparities = 48;
  const DisparityRange r = MatcherDisparityRange(o);
  EXPECT_NEAR(r.min_px, 2.0, kPrecision);
  EXPECT_NEAR(r.max_px, 49.0, kPrecision);
  EXPECT_NEAR(r.step_px, 1.0 / 16.0, kPrecision);
}

// stereo_msgs: any disparity below min_disparity is invalid. The smallest
// match the conversion keeps is min itself, the raw value just below it is
// written as 0, below min, also when min_disparity is 0.
TEST(DisparityRangeTest, NoMatchLiesBelowMinAndTheLowestMatchAtIt) {
  for (const int min_disparity : {0, 2}) {
    MatcherOptions o;
    o.min_disparity = min_disparity;
    const DisparityRange r = MatcherDisparityRange(o);
    EXPECT_GT(r.min_px, 0.0);
    const auto lowest = static_cast<std::int16_t>(std::lround(r.min_px * 16.0));
    const cv::Mat fixed = (cv::Mat_<std::int16_t>(1, 2) << lowest, lowest - 1);
    cv::Mat d;
    FixedPointToDisparity(fixed, min_disparity, cv::Rect(), &d);
    EXPECT_FLOAT_EQ(d.at<float>(0, 0), static_cast<float>(r.min_px)) << min_disparity;
    EXPECT_LT(d.at<float>(0, 1), r.min_px) << min_disparity;
    EXPECT_EQ(d.at<float>(0, 1), 0.0f) << min_disparity;
  }
  MatcherOptions zero;
  zero.min_disparity = 0;
  EXPECT_NEAR(MatcherDisparityRange(zero).min_px, 1.0 / 16.0, kPrecision);
}

TEST(FixedPointToDisparityTest, ScalesAndMarksNoMatchAsZero) {
  // OpenCV's "no match" for min_disparity 0 is -16.
  const cv::Mat fixed = (cv::Mat_<std::int16_t>(2, 4) << -16, 0, 16, 37, 160, 8, -1, 1008);
  cv::Mat d;
  FixedPointToDisparity(fixed, 0, cv::Rect(), &d);
  ASSERT_EQ(d.type(), CV_32FC1);
  const float expected[2][4] = {{0.f, 0.f, 1.f, 37.f / 16.f}, {10.f, 0.5f, 0.f, 63.f}};
  for (int v = 0; v < 2; ++v) {
    for (int u = 0; u < 4; ++u) EXPECT_NEAR(d.at<float>(v, u), expected[v][u], kPrecision);
  }
}

TEST(FixedPointToDisparityTest, HonoursMinDisparityAndWindow) {
  const cv::Mat fixed = (cv::Mat_<std::int16_t>(2, 4) << 47, 48, 64, 80, 48, 64, 80, 96);
  cv::Mat d;
  FixedPointToDisparity(fixed, 3, cv::Rect(), &d);  // "no match" is 32, matches start at 48
  EXPECT_NEAR(d.at<float>(0, 0), 0.0, kPrecision);
  EXPECT_NEAR(d.at<float>(0, 1), 3.0, kPrecision);
  FixedPointToDisparity(fixed, 3, cv::Rect(1, 1, 2, 1), &d);
  EXPECT_NEAR(d.at<float>(0, 2), 0.0, kPrecision);  // outside the window
  EXPECT_NEAR(d.at<float>(1, 0), 0.0, kPrecision);
  EXPECT_NEAR(d.at<float>(1, 1), 4.0, kPrecision);
  EXPECT_NEAR(d.at<float>(1, 2), 5.0, kPrecision);
  EXPECT_NEAR(d.at<float>(1, 3), 0.0, kPrecision);
}

TEST(StereoMatcherTest, RejectsBadInput) {
  StereoMatcher matcher{MatcherOptions{}};
  cv::Mat d;
  EXPECT_THROW(matcher.Compute(cv::Mat(480, 640, CV_8UC3), cv::Mat(480, 640, CV_8UC3), &d),
               std::invalid_argument);
  EXPECT_THROW(matcher.Compute(cv::Mat(480, 640, CV_8UC1), cv::Mat(480, 600, CV_8UC1), &d),
               std::invalid_argument);
  EXPECT_THROW(matcher.Compute(cv::Mat(480, 60, CV_8UC1), cv::Mat(480, 60, CV_8UC1), &d),
               std::invalid_argument);
}

std::string AlgorithmName(const ::testing::TestParamInfo<MatcherAlgorithm>& info) {
  return info.param == MatcherAlgorithm::kBlockMatching ? "StereoBM" : "StereoSGBM";
}

class ShiftedPlaneTest : public ::testing::TestWithParam<MatcherAlgorithm> {};

TEST_P(ShiftedPlaneTest, FindsTheShiftEverywhereInTheWindow) {
  constexpr int kShiftPx = 11;
  cv::Mat left, right;
  ShiftedPair({320, 240}, kShiftPx, &left, &right);
  MatcherOptions o;
  o.algorithm = GetParam();
  o.num_disparities = 32;
  o.block_size = GetParam() == MatcherAlgorithm::kBlockMatching ? 11 : 5;
  StereoMatcher matcher(o);
  cv::Mat d;
  matcher.Compute(left, right, &d);
  ASSERT_EQ(d.type(), CV_32FC1);
  ASSERT_EQ(d.size(), left.size());
  const cv::Rect window = ValidWindow(left.size(), o);
  const auto [median, fill] = MedianAndFill(d, window);
  EXPECT_NEAR(median, kShiftPx, 1.0 / 16.0);
  EXPECT_GT(fill, 0.95);
  // Nothing outside the valid window.
  cv::Mat outside = d.clone();
  outside(window).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside), 0);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, ShiftedPlaneTest,
                         ::testing::Values(MatcherAlgorithm::kBlockMatching,
                                           MatcherAlgorithm::kSemiGlobal),
                         AlgorithmName);

// A rendered scene pair: matched disparities against the exact ones.
class ScenePairTest : public ::testing::TestWithParam<MatcherAlgorithm> {};

TEST_P(ScenePairTest, MatchesTheTruthOnFloorAndObstacles) {
  const scene::Scene scene(testing::TestScene());
  const scene::Frame frame = scene.Render(0.0, true);
  ASSERT_EQ(frame.left.type(), CV_8UC1);
  ASSERT_EQ(frame.right.type(), CV_8UC1);
  MatcherOptions o;
  o.algorithm = GetParam();
  if (o.algorithm == MatcherAlgorithm::kSemiGlobal) o.block_size = 5;
  StereoMatcher matcher(o);
  cv::Mat d;
  matcher.Compute(frame.left, frame.right, &d);
  const cv::Rect window = ValidWindow(d.size(), o);
  const double max_truth = MatcherDisparityRange(o).max_px;
  const auto floor = testing::CompareWithTruth(d, frame.disparity, frame.label, window, max_truth,
                                               testing::IsFloor);
  const auto obstacles = testing::CompareWithTruth(d, frame.disparity, frame.label, window,
                                                   max_truth, testing::IsObstacle);
  ASSERT_GT(floor.truth_pixels, 10000);
  ASSERT_GT(obstacles.truth_pixels, 2000);
  EXPECT_LT(floor.median_error_px, 1.0);
  EXPECT_LT(obstacles.median_error_px, 1.0);
  EXPECT_GT(floor.matched_fraction, 0.7);
  EXPECT_GT(obstacles.matched_fraction, 0.7);
  RecordProperty("floor_median_error_px", std::to_string(floor.median_error_px));
  RecordProperty("floor_matched_fraction", std::to_string(floor.matched_fraction));
  RecordProperty("obstacle_median_error_px", std::to_string(obstacles.median_error_px));
  RecordProperty("obstacle_matched_fraction", std::to_string(obstacles.matched_fraction));
  std::printf("floor: median error %.3f px, matched %.3f; obstacles: %.3f px, %.3f\n",
              floor.median_error_px, floor.matched_fraction, obstacles.median_error_px,
              obstacles.matched_fraction);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, ScenePairTest,
                         ::testing::Values(MatcherAlgorithm::kBlockMatching,
                                           MatcherAlgorithm::kSemiGlobal),
                         AlgorithmName);

}  // namespace
}  // namespace xhmap::stereo
