#include "services/camera/stereo/scene_source.h"

#include <gtest/gtest.h>

#include "services/camera/stereo/stereo_test_util.h"

namespace xhmap::stereo {
namespace {

constexpr double kPrecision = 1e-12;

scene::SceneOptions MovingScene() {
  scene::SceneOptions o = testing::TestScene();
  o.boxes[0].velocity_mps = {0.0, -0.5};
  return o;
}

TEST(SceneSourceTest, GroundTruthModeDeliversTheSceneDisparity) {
  SceneSourceOptions o;
  o.mode = SceneSourceMode::kGroundTruth;
  o.rate_hz = 10.0;
  SceneSource source(MovingScene(), o);
  const scene::Scene reference(MovingScene());
  StereoFrame frame;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(source.Next(&frame));
    EXPECT_EQ(frame.index, i);
    EXPECT_NEAR(frame.time_s, i / 10.0, kPrecision);
    EXPECT_FALSE(frame.has_pair());
    ASSERT_TRUE(frame.has_disparity());
    const scene::Frame expected = reference.Render(i / 10.0);
    EXPECT_EQ(cv::norm(frame.disparity, expected.disparity, cv::NORM_INF), 0.0);
  }
  // The moving box changes the frames.
  EXPECT_GT(cv::norm(reference.Render(0.0).disparity, frame.disparity, cv::NORM_INF), 1.0);
}

TEST(SceneSourceTest, PairModeDeliversTheRenderedImages) {
  SceneSource source(MovingScene(), SceneSourceOptions{});
  const scene::Scene reference(MovingScene());
  StereoFrame frame;
  ASSERT_TRUE(source.Next(&frame));
  ASSERT_TRUE(frame.has_pair());
  EXPECT_FALSE(frame.has_disparity());
  const scene::Frame expected = reference.Render(0.0, true);
  EXPECT_EQ(cv::norm(frame.left, expected.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(frame.right, expected.right, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(source.last_render().disparity, expected.disparity, cv::NORM_INF), 0.0);
}

TEST(SceneSourceTest, FiniteScenesEndOrLoop) {
  SceneSourceOptions o;
  o.mode = SceneSourceMode::kGroundTruth;
  o.num_frames = 2;
  o.rate_hz = 5.0;
  o.start_time_s = 1.0;
  o.loop = false;
  SceneSource once(MovingScene(), o);
  StereoFrame frame;
  EXPECT_TRUE(once.Next(&frame));
  EXPECT_TRUE(once.Next(&frame));
  EXPECT_FALSE(once.Next(&frame));

  o.loop = true;
  SceneSource looping(MovingScene(), o);
  const scene::Scene reference(MovingScene());
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(looping.Next(&frame));
    EXPECT_EQ(frame.index, i);
    EXPECT_NEAR(frame.time_s, i / 5.0, kPrecision);
    const double scene_time = 1.0 + (i % 2) / 5.0;
    EXPECT_NEAR(looping.last_render().time_s, scene_time, kPrecision);
    EXPECT_EQ(cv::norm(frame.disparity, reference.Render(scene_time).disparity, cv::NORM_INF), 0.0);
  }
}

TEST(SceneSourceOptionsTest, ProblemsNameTheKey) {
  SceneSourceOptions o;
  o.rate_hz = -1.0;
  EXPECT_EQ(FindSceneSourceOptionsProblem(o)->key, "rate_hz");
  o.rate_hz = 15.0;
  o.num_frames = -3;
  EXPECT_EQ(FindSceneSourceOptionsProblem(o)->key, "num_frames");
  EXPECT_THROW(SceneSource(MovingScene(), o), std::invalid_argument);
}

}  // namespace
}  // namespace xhmap::stereo
