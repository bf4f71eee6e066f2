#include "services/camera/scene/texture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_testing.h"
#include "services/common/geometry/angles.h"

namespace xhmap::scene {
namespace {

using testing::Bilinear;
using testing::DispAt;
using testing::LabelAt;
using testing::MakeBox;

// --- Images ---------------------------------------------------------------------------

// Mean absolute grey difference between left (u, v) and right (u - d - shift, v)
// over pixels with 'label' in the left view that are visible in both.
double StereoResidual(const Frame& f, std::uint16_t label, double shift, int* count) {
  double sum = 0.0;
  int n = 0;
  for (int v = 1; v < f.left.rows - 1; ++v) {
    for (int u = 1; u < f.left.cols - 1; ++u) {
      if (LabelAt(f, u, v) != label) continue;
      const double ur = u - DispAt(f, u, v) - shift;
      if (ur < 1.0 || ur > f.left.cols - 2) continue;
      sum += std::abs(Bilinear(f.right, ur, v) - f.left.at<std::uint8_t>(v, u));
      ++n;
    }
  }
  if (count) *count = n;
  return n ? sum / n : 0.0;
}

TEST(SceneImageTest, RightViewIsTheLeftShiftedByTheDisparity) {
  SceneOptions o = testing::DemoCameraScene(0.1);
  o.boxes.push_back(MakeBox(2.0, 0.0, 0.4, 1.2, 1.0));  // a wide front face
  const Frame f = Scene(o).Render(0.0, true);
  ASSERT_EQ(f.left.type(), CV_8UC1);
  ASSERT_EQ(f.right.size(), f.left.size());
  int n_floor = 0, n_box = 0;
  const double floor_residual = StereoResidual(f, kLabelFloor, 0.0, &n_floor);
  const double floor_shifted = StereoResidual(f, kLabelFloor, 2.0, nullptr);
  const double box_residual = StereoResidual(f, kLabelObstacleBase, 0.0, &n_box);
  const double box_shifted = StereoResidual(f, kLabelObstacleBase, 2.0, nullptr);
  ASSERT_GT(n_floor, 50000);
  ASSERT_GT(n_box, 10000);
  // Occlusion edges and bilinear sampling leave a small residual; a wrong
  // disparity leaves a large one.
  EXPECT_LT(floor_residual, 4.0);
  EXPECT_LT(box_residual, 4.0);
  EXPECT_GT(floor_shifted, 4.0 * floor_residual);
  EXPECT_GT(box_shifted, 4.0 * box_residual);
}

TEST(SceneImageTest, RightViewMatchesOnAShapedFloor) {
  // A ramp, a kerb (its face textured over y and z) and a cross slope: the
  // right camera, 0.12 m to the side, sees the same surfaces.
  SceneOptions o = testing::DemoCameraScene(0.1);
  o.ground.segments = {FloorSegment{2.5, 6.0 * geometry::kRadPerDeg, 0.0},
                       FloorSegment{4.0, 0.0, 0.15}};
  o.ground.cross_slope_rad = 3.0 * geometry::kRadPerDeg;
  o.boxes.push_back(MakeBox(3.2, 0.6, 0.4, 0.4, 0.6));
  const Frame f = Scene(o).Render(0.0, true);
  int n_floor = 0;
  const double floor_residual = StereoResidual(f, kLabelFloor, 0.0, &n_floor);
  const double floor_shifted = StereoResidual(f, kLabelFloor, 2.0, nullptr);
  ASSERT_GT(n_floor, 50000);
  EXPECT_LT(floor_residual, 4.0);
  EXPECT_GT(floor_shifted, 4.0 * floor_residual);
}

TEST(SceneImageTest, TextureHasContrastForBlockMatching) {
  SceneOptions o = testing::DemoCameraScene(0.1);
  o.boxes.push_back(MakeBox(2.5, 0.5, 0.4, 0.6, 0.8, 0.3));
  o.cylinders.push_back(Cylinder{{4.0, -0.8}, 0.25, 1.0, {0.0, 0.0}});
  o.max_range_m = 8.0;
  const Frame f = Scene(o).Render(0.0, true);
  cv::Scalar mean, stddev;
  cv::meanStdDev(f.left, mean, stddev, f.label > 0);
  EXPECT_GT(stddev[0], 30.0);
  const auto bm = cv::StereoBM::create(64, 15);
  cv::Mat raw;
  bm->compute(f.left, f.right, raw);
  int valid = 0, good = 0;
  for (int v = 0; v < raw.rows; ++v) {
    for (int u = 80; u < raw.cols - 10; ++u) {  // StereoBM leaves the left band empty
      const float truth = DispAt(f, u, v);
      if (truth <= 0.0f) continue;
      ++valid;
      const double measured = raw.at<std::int16_t>(v, u) / 16.0;
      if (measured > 0.0 && std::abs(measured - truth) < 1.0) ++good;
    }
  }
  ASSERT_GT(valid, 50000);
  EXPECT_GT(double(good) / valid, 0.85);
}

TEST(SceneImageTest, WithoutImagesTheyAreEmpty) {
  Frame f = Scene(testing::DemoCameraScene()).Render(0.0, true);
  ASSERT_FALSE(f.left.empty());
  Scene(testing::DemoCameraScene()).RenderInto(0.0, false, f);
  EXPECT_TRUE(f.left.empty());
  EXPECT_TRUE(f.right.empty());
  EXPECT_EQ(f.disparity.type(), CV_32FC1);
  EXPECT_EQ(f.label.type(), CV_16UC1);
}

TEST(SceneTextureTest, TextureIsBoundedAndDeterministic) {
  double lo = 1.0, hi = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double t = Texture(0.013 * i, 0.007 * i, 17, 0.004);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
    ASSERT_EQ(t, Texture(0.013 * i, 0.007 * i, 17, 0.004));
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_GT(hi - lo, 0.5);  // stretched contrast
  // Lattice noise at a lattice point is the lattice value itself, in [0, 1).
  const double n = ValueNoise(3.0, -2.0, 5);
  EXPECT_GE(n, 0.0);
  EXPECT_LT(n, 1.0);
}

}  // namespace
}  // namespace xhmap::scene
