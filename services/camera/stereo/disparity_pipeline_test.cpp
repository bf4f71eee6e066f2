#include "services/camera/stereo/disparity_pipeline.h"

#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "services/camera/stereo/image_pair_source.h"
#include "services/camera/stereo/scene_source.h"
#include "services/camera/stereo/stereo_test_util.h"
#include "services/common/disparity_io/disparity_io.h"

namespace xhmap::stereo {
namespace {

constexpr double kPrecision = 1e-9;

// Hands out fixed frames, then ends.
class FixedSource : public FrameSource {
 public:
  explicit FixedSource(std::vector<StereoFrame> frames) : frames_(std::move(frames)) {}
  bool Next(StereoFrame* frame) override {
    if (next_ >= frames_.size()) return false;
    *frame = frames_[next_++];
    return true;
  }
  std::string Describe() const override { return "fixed frames"; }

 private:
  std::vector<StereoFrame> frames_;
  std::size_t next_ = 0;
};

// Warps a rectified image back to the raw image of a camera with 'k', 'd',
// 'r', 'p': raw pixel q shows the rectified image at undistortPoints(q).
cv::Mat Unrectify(const cv::Mat& rectified, const cv::Mat& k, const cv::Mat& d, const cv::Mat& r,
                  const cv::Mat& p) {
  std::vector<cv::Point2f> raw;
  raw.reserve(rectified.total());
  for (int v = 0; v < rectified.rows; ++v) {
    for (int u = 0; u < rectified.cols; ++u) raw.emplace_back(float(u), float(v));
  }
  std::vector<cv::Point2f> rect;
  cv::undistortPoints(raw, rect, k, d, r, p);
  cv::Mat map_x(rectified.size(), CV_32FC1), map_y(rectified.size(), CV_32FC1);
  for (std::size_t i = 0; i < rect.size(); ++i) {
    map_x.at<float>(int(i) / rectified.cols, int(i) % rectified.cols) = rect[i].x;
    map_y.at<float>(int(i) / rectified.cols, int(i) % rectified.cols) = rect[i].y;
  }
  cv::Mat out;
  cv::remap(rectified, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar());
  return out;
}

TEST(DisparityPipelineTest, MatchesRenderedScenePairs) {
  const scene::SceneOptions scene = testing::TestScene();
  DisparityPipelineOptions o;
  o.camera = scene.camera;
  DisparityPipeline pipeline(std::make_unique<SceneSource>(scene, SceneSourceOptions{}), o);
  DisparityFrame out;
  ASSERT_TRUE(pipeline.Next(&out));
  EXPECT_EQ(out.index, 0);
  ASSERT_EQ(out.disparity.type(), CV_32FC1);
  ASSERT_EQ(out.disparity.size(), cv::Size(640, 480));
  EXPECT_NEAR(out.camera.focal_px, scene.camera.focal_px, kPrecision);
  EXPECT_NEAR(out.camera.baseline_m, scene.camera.baseline_m, kPrecision);
  // No match is 0; the smallest match is 1/16 (min_disparity 0).
  EXPECT_NEAR(out.range.min_px, 1.0 / 16.0, kPrecision);
  EXPECT_NEAR(out.range.max_px, 63.0, kPrecision);
  EXPECT_NEAR(out.range.step_px, 1.0 / 16.0, kPrecision);
  EXPECT_EQ(out.valid_window, ValidWindow({640, 480}, o.matcher));
  EXPECT_GT(out.valid_fraction, 0.5);
  EXPECT_LE(out.valid_fraction, 1.0);
  ASSERT_EQ(out.left_rectified.size(), cv::Size(640, 480));

  auto& source = static_cast<SceneSource&>(pipeline.source());
  const scene::Frame& truth = source.last_render();
  EXPECT_EQ(cv::norm(out.left_rectified, truth.left, cv::NORM_INF), 0.0);
  const auto all =
      testing::CompareWithTruth(out.disparity, truth.disparity, truth.label, out.valid_window,
                                out.range.max_px, [](std::uint16_t l) { return l != 0; });
  EXPECT_LT(all.median_error_px, 1.0);
  ASSERT_TRUE(pipeline.Next(&out));
  EXPECT_EQ(out.index, 1);
}

TEST(DisparityPipelineTest, PassesReadyDisparitiesThrough) {
  StereoFrame frame;
  frame.index = 4;
  frame.time_s = 0.25;
  frame.disparity = cv::Mat(480, 640, CV_32FC1, cv::Scalar(0));
  frame.disparity(cv::Rect(0, 0, 320, 480)).setTo(12.5);
  DisparityPipelineOptions o;
  DisparityPipeline pipeline(std::make_unique<FixedSource>(std::vector<StereoFrame>{frame}), o);
  DisparityFrame out;
  ASSERT_TRUE(pipeline.Next(&out));
  EXPECT_EQ(out.index, 4);
  EXPECT_NEAR(out.time_s, 0.25, kPrecision);
  EXPECT_EQ(cv::norm(out.disparity, frame.disparity, cv::NORM_INF), 0.0);
  EXPECT_TRUE(out.left_rectified.empty());
  // The source's step: the smallest value it holds, above the no-match 0.
  EXPECT_NEAR(out.range.min_px, 1.0 / 16.0, kPrecision);
  EXPECT_NEAR(out.range.max_px, 12.5, kPrecision);
  EXPECT_NEAR(out.range.step_px, 1.0 / 16.0, kPrecision);
  EXPECT_EQ(out.valid_window, cv::Rect(0, 0, 640, 480));
  EXPECT_NEAR(out.valid_fraction, 0.5, kPrecision);
  EXPECT_FALSE(pipeline.Next(&out));
}

// A ready value between 0 and the step is a valid disparity: min goes down
// to it, so nothing valid lies below min.
TEST(DisparityPipelineTest, ReadyMinimumCoversValuesBelowTheStep) {
  StereoFrame frame;
  frame.disparity = cv::Mat(480, 640, CV_32FC1, cv::Scalar(0));
  frame.disparity.at<float>(10, 10) = 0.03f;
  frame.disparity.at<float>(10, 11) = 7.0f;
  DisparityPipeline pipeline(std::make_unique<FixedSource>(std::vector<StereoFrame>{frame}),
                             DisparityPipelineOptions{});
  DisparityFrame out;
  ASSERT_TRUE(pipeline.Next(&out));
  EXPECT_NEAR(out.range.min_px, 0.03, 1e-6);
  EXPECT_NEAR(out.range.max_px, 7.0, kPrecision);
}

TEST(DisparityPipelineTest, RefusesFramesOfAnotherSize) {
  StereoFrame frame;
  frame.left = cv::Mat(240, 320, CV_8UC1, cv::Scalar(0));
  frame.right = frame.left.clone();
  DisparityPipelineOptions o;  // 640x480 camera
  DisparityPipeline pipeline(std::make_unique<FixedSource>(std::vector<StereoFrame>{frame}), o);
  DisparityFrame out;
  EXPECT_THROW(pipeline.Next(&out), SourceError);
  EXPECT_THROW(DisparityPipeline(nullptr, o), std::invalid_argument);
}

// Raw (distorted, unrectified) images of the scene as the example
// calibration's cameras would see them; the pipeline must undo it all.
TEST(DisparityPipelineTest, RectifiesRawPairsWithTheExampleCalibration) {
  const std::string source_dir = testing::SourceDir();
  if (source_dir.empty()) GTEST_SKIP() << "XHMAP_SOURCE_DIR is not set";
  const StereoCalibration c =
      LoadOpenCvStereoCalibration(source_dir + "/config/calibration/stereo_example.yaml");
  scene::SceneOptions scene_options = testing::TestScene();
  scene_options.camera = RectifiedCamera(c);
  const scene::Frame truth = scene::Scene(scene_options).Render(0.0, true);

  StereoFrame raw;
  raw.left = Unrectify(truth.left, c.k1, c.d1, c.r1, c.p1);
  raw.right = Unrectify(truth.right, c.k2, c.d2, c.r2, c.p2);
  // The raw images really are different from the rectified ones.
  EXPECT_GT(cv::norm(raw.left, truth.left, cv::NORM_L1) / double(raw.left.total()), 10.0);

  DisparityPipelineOptions o;
  o.calibration = c;
  DisparityPipeline pipeline(std::make_unique<FixedSource>(std::vector<StereoFrame>{raw}), o);
  DisparityFrame out;
  ASSERT_TRUE(pipeline.Next(&out));
  EXPECT_NEAR(out.camera.focal_px, c.p1.at<double>(0, 0), kPrecision);
  EXPECT_NEAR(out.camera.baseline_m, 0.12, 1e-3);
  const auto q =
      testing::CompareWithTruth(out.disparity, truth.disparity, truth.label, out.valid_window,
                                out.range.max_px, [](std::uint16_t l) { return l != 0; });
  std::printf("raw pair: median error %.3f px, matched %.3f\n", q.median_error_px,
              q.matched_fraction);
  EXPECT_LT(q.median_error_px, 1.0);
  EXPECT_GT(q.matched_fraction, 0.6);
}

// The real KITTI pair: matched disparities against its sparse ground truth.
struct KittiCase {
  const char* name;
  MatcherAlgorithm algorithm;
  int block_size;
  int uniqueness_ratio;
  double min_matched_fraction;
};

class KittiPairTest : public ::testing::TestWithParam<KittiCase> {};

TEST_P(KittiPairTest, MatchesTheSparseGroundTruth) {
  const std::string data = testing::SharedDataDir();
  if (data.empty()) GTEST_SKIP() << "shared data folder (../shared/data) is absent";
  ImagePairSourceOptions files;
  files.left.files = {data + "/kitti/000010_10_left.png"};
  files.right.files = {data + "/kitti/000010_10_right.png"};
  DisparityPipelineOptions o;
  o.camera = geometry::StereoCamera{{707.0912, 0.537, 601.8873, 183.1104}, 1226, 370};
  o.matcher.algorithm = GetParam().algorithm;
  o.matcher.num_disparities = 128;
  o.matcher.block_size = GetParam().block_size;
  o.matcher.uniqueness_ratio = GetParam().uniqueness_ratio;
  if (o.matcher.algorithm == MatcherAlgorithm::kSemiGlobal) o.matcher.pre_filter_cap = 63;
  DisparityPipeline pipeline(std::make_unique<ImagePairSource>(files), o);
  DisparityFrame out;
  ASSERT_TRUE(pipeline.Next(&out));
  const cv::Mat truth = io::ReadDisparity(data + "/kitti/000010_10_disp_noc.png");
  const cv::Mat label(truth.size(), CV_16UC1, cv::Scalar(scene::kLabelFloor));
  const auto q = testing::CompareWithTruth(out.disparity, truth, label, out.valid_window,
                                           out.range.max_px, testing::IsFloor);
  std::printf("KITTI: median error %.3f px, matched %.3f of %d truth pixels, bad %.3f\n",
              q.median_error_px, q.matched_fraction, q.truth_pixels, q.bad_fraction);
  ASSERT_GT(q.truth_pixels, 10000);
  EXPECT_LT(q.median_error_px, 1.0);
  EXPECT_GT(q.matched_fraction, GetParam().min_matched_fraction);
  EXPECT_LT(q.bad_fraction, 0.1);
}

// Bounds about 0.1 below what this OpenCV build reaches (BM 0.57, SGBM 0.88).
INSTANTIATE_TEST_SUITE_P(
    Matchers, KittiPairTest,
    ::testing::Values(KittiCase{"StereoBM", MatcherAlgorithm::kBlockMatching, 15, 5, 0.45},
                      KittiCase{"StereoSGBM", MatcherAlgorithm::kSemiGlobal, 5, 10, 0.75}),
    [](const ::testing::TestParamInfo<KittiCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace xhmap::stereo
