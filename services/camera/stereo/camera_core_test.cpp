#include "services/camera/stereo/camera_core.h"

#include <gtest/gtest.h>

#include "services/camera/stereo/linked_media_sources.h"
#include "services/camera/stereo/stereo_test_util.h"

namespace xhmap::stereo {
namespace {

constexpr double kPrecision = 1e-12;

CameraOptions SceneOptions() {
  CameraOptions o;
  o.scene = testing::TestScene();
  o.rate_hz = 20.0;
  return o;
}

std::string KeyOf(const CameraOptions& o) {
  const auto p = FindCameraOptionsProblem(o);
  return p ? p->key : std::string();
}

TEST(CameraCoreTest, SceneOptionsBuildAMatchingPipeline) {
  const CameraOptions o = SceneOptions();
  EXPECT_EQ(KeyOf(o), "");
  auto pipeline = CreateDisparityPipeline(o, nullptr);
  DisparityFrame a, b;
  ASSERT_TRUE(pipeline->Next(&a));
  ASSERT_TRUE(pipeline->Next(&b));
  EXPECT_EQ(b.index, 1);
  EXPECT_NEAR(b.time_s, 1.0 / 20.0, kPrecision);  // the shared rate_hz wins
  EXPECT_NEAR(b.camera.focal_px, o.scene.camera.focal_px, kPrecision);
  EXPECT_FALSE(b.left_rectified.empty());
  EXPECT_GT(b.valid_fraction, 0.5);
}

TEST(CameraCoreTest, GroundTruthModeSkipsMatching) {
  CameraOptions o = SceneOptions();
  o.scene_source.mode = SceneSourceMode::kGroundTruth;
  o.scene_source.num_frames = 1;
  o.loop = false;
  auto pipeline = CreateDisparityPipeline(o, nullptr);
  DisparityFrame frame;
  ASSERT_TRUE(pipeline->Next(&frame));
  const scene::Frame truth = scene::Scene(o.scene).Render(0.0);
  EXPECT_EQ(cv::norm(frame.disparity, truth.disparity, cv::NORM_INF), 0.0);
  EXPECT_EQ(frame.valid_window, cv::Rect(0, 0, 640, 480));
  EXPECT_FALSE(pipeline->Next(&frame));  // one frame, no loop
}

TEST(CameraCoreTest, ProblemsCarryTheirSectionPath) {
  CameraOptions o = SceneOptions();
  o.rate_hz = 0.0;
  EXPECT_EQ(KeyOf(o), "rate_hz");
  o = SceneOptions();
  o.pipeline.matcher.num_disparities = 24;
  EXPECT_EQ(KeyOf(o), "matcher.num_disparities");
  o = SceneOptions();
  o.pipeline.calibration = IdentityCalibration(o.scene.camera);
  EXPECT_EQ(KeyOf(o), "calibration");
  o = SceneOptions();
  o.scene_source.num_frames = -1;
  EXPECT_EQ(KeyOf(o), "source.scene.num_frames");
  o = SceneOptions();
  o.source_type = SourceType::kFiles;
  o.files.left.pattern = "left.png";
  o.files.right.pattern = "right_%d.png";
  EXPECT_EQ(KeyOf(o), "source.files.left.pattern");
  EXPECT_THROW(CreateFrameSource(o, &LinkedMediaSources()), std::invalid_argument);
  o = SceneOptions();
  o.source_type = SourceType::kFiles;
  o.files.left.pattern = "l_%d.png";
  o.files.right.pattern = "r_%d.png";
  o.pipeline.calibration = IdentityCalibration(o.scene.camera);
  o.pipeline.calibration->p2.at<double>(0, 3) = 1.0;
  EXPECT_EQ(KeyOf(o), "calibration.P2");
}

TEST(CameraCoreTest, MissingInputsAreSourceErrors) {
  CameraOptions o = SceneOptions();
  o.source_type = SourceType::kVideo;
  o.video.layout = VideoLayout::kSideBySide;
  o.video.left_device = "/nonexistent/xhmap_camera";
  EXPECT_THROW(CreateFrameSource(o, &LinkedMediaSources()), SourceError);
  o.source_type = SourceType::kReplay;
  o.replay.files.pattern = "/nonexistent/disp_%06d.pfm";
  EXPECT_THROW(CreateFrameSource(o, &LinkedMediaSources()), SourceError);
}

TEST(CameraCoreTest, OnlyFileAndDeviceSourcesNeedMediaSources) {
  EXPECT_FALSE(NeedsMediaSources(SourceType::kScene));
  EXPECT_TRUE(NeedsMediaSources(SourceType::kFiles));
  EXPECT_TRUE(NeedsMediaSources(SourceType::kVideo));
  EXPECT_TRUE(NeedsMediaSources(SourceType::kReplay));
  CameraOptions o = SceneOptions();
  EXPECT_NE(CreateFrameSource(o, nullptr), nullptr);
  o.source_type = SourceType::kReplay;
  o.replay.files.pattern = "/nonexistent/disp_%06d.pfm";
  try {
    CreateFrameSource(o, nullptr);
    FAIL() << "expected a SourceError";
  } catch (const SourceError& e) {
    EXPECT_NE(std::string(e.what()).find("not available"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace xhmap::stereo
