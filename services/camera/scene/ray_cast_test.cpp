#include "services/camera/scene/ray_cast.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_testing.h"
#include "services/common/geometry/angles.h"

namespace xhmap::scene {
namespace {

using testing::DispAt;
using testing::Fb;
using testing::LabelAt;
using testing::MakeBox;

constexpr double kPrecision = 1e-3;  // [px] disparities are stored as float

// --- Boxes and cylinders ----------------------------------------------------------

// Checks that row 'v' shows the first obstacle on the columns within
// 'half_width' [px] of cx and not beyond (half a pixel of slack either way);
// returns the number of columns that show it.
int CheckSilhouetteOnRow(const Frame& f, const geometry::StereoCamera& c, double half_width,
                         int v) {
  int columns = 0;
  for (int u = 0; u < c.width; ++u) {
    const double offset = std::abs(u - c.cx_px);
    const bool on = LabelAt(f, u, v) == kLabelObstacleBase;
    if (offset < half_width - 0.5) {
      EXPECT_TRUE(on) << "u " << u;
    }
    if (offset > half_width + 0.5) {
      EXPECT_FALSE(on) << "u " << u;
    }
    columns += on;
  }
  return columns;
}

TEST(SceneObstacleTest, BoxStraightAheadShowsItsFrontFace) {
  SceneOptions o = testing::DemoCameraScene(0.0);
  constexpr double kX = 3.0, kSx = 0.4, kSy = 0.6, kSz = 1.0;
  o.boxes.push_back(MakeBox(kX, 0.0, kSx, kSy, kSz));
  const Frame f = Scene(o).Render(0.0);
  const double front = kX - kSx / 2.0;
  const double d_front = Fb(o) / front;
  // Rows the front face covers: from its top edge z = 1 m to the floor.
  const double v_top = o.camera.cy_px - o.camera.focal_px * (kSz - o.mounting.height_m) / front;
  const double v_bottom = o.camera.cy_px + o.camera.focal_px * o.mounting.height_m / front;
  for (int v = static_cast<int>(std::ceil(v_top + 0.5)); v < v_bottom - 0.5; ++v) {
    for (const int u : {319, 320}) {
      ASSERT_EQ(LabelAt(f, u, v), kLabelObstacleBase) << "v " << v;
      ASSERT_NEAR(DispAt(f, u, v), d_front, kPrecision) << "v " << v;
    }
  }
  EXPECT_NE(LabelAt(f, 319, static_cast<int>(std::floor(v_top - 1.0))), kLabelObstacleBase);
  // Columns: the face spans cx +- f (sy / 2) / front.
  const double half_width = o.camera.focal_px * (kSy / 2.0) / front;
  const int columns = CheckSilhouetteOnRow(f, o.camera, half_width, 240);
  const int expected = 2 * static_cast<int>(std::floor(half_width + 0.5));  // cx is a half pixel
  EXPECT_EQ(columns, expected);
}

TEST(SceneObstacleTest, YawTurnsTheBox) {
  // A box turned by 90 degrees is the same as one with its sizes swapped.
  SceneOptions a = testing::DemoCameraScene(0.1);
  a.boxes.push_back(MakeBox(2.5, 0.3, 0.6, 0.3, 0.5, 90.0 * geometry::kRadPerDeg));
  SceneOptions b = testing::DemoCameraScene(0.1);
  b.boxes.push_back(MakeBox(2.5, 0.3, 0.3, 0.6, 0.5));
  const Frame fa = Scene(a).Render(0.0);
  const Frame fb = Scene(b).Render(0.0);
  EXPECT_EQ(cv::countNonZero(fa.label != fb.label), 0);
  EXPECT_LT(cv::norm(fa.disparity, fb.disparity, cv::NORM_INF), kPrecision);
  // Turned 45 degrees, the corner points at the camera from depth
  // x_c = x - sx / sqrt(2); the faces recede at 45 degrees, so the ray of
  // column u sees depth z = x_c + |u - cx| z / f.
  SceneOptions c = testing::DemoCameraScene(0.0);
  c.boxes.push_back(MakeBox(3.0, 0.0, 0.4, 0.4, 1.0, 45.0 * geometry::kRadPerDeg));
  const Frame fc = Scene(c).Render(0.0);
  const double corner = 3.0 - 0.4 / std::sqrt(2.0);
  for (const int u : {300, 319, 320, 335}) {
    const double z = corner / (1.0 - std::abs(u - c.camera.cx_px) / c.camera.focal_px);
    EXPECT_NEAR(DispAt(fc, u, 240), Fb(c) / z, kPrecision) << "u " << u;
  }
}

TEST(SceneObstacleTest, CylinderStraightAhead) {
  SceneOptions o = testing::DemoCameraScene(0.0);
  Cylinder c;
  c.center_m = {3.0, 0.0};
  c.radius_m = 0.3;
  c.height_m = 0.9;
  o.cylinders.push_back(c);
  const Frame f = Scene(o).Render(0.0);
  // Nearest point of the side: depth x - r (the ray of column 319 is 1 mrad
  // off the axis).
  EXPECT_NEAR(DispAt(f, 319, 240), Fb(o) / 2.7, 1e-3);
  // Silhouette: tangent rays at asin(r / x) either side of the axis.
  const double half_width = o.camera.focal_px * std::tan(std::asin(0.3 / 3.0));
  CheckSilhouetteOnRow(f, o.camera, half_width, 240);
}

TEST(SceneObstacleTest, CylinderTopIsSeenFromAbove) {
  SceneOptions o = testing::DemoCameraScene(0.3);
  Cylinder c;
  c.center_m = {2.0, 0.0};
  c.radius_m = 0.4;
  c.height_m = 0.3;  // below the camera at 0.6 m
  o.cylinders.push_back(c);
  const Frame f = Scene(o).Render(0.0);
  // The ray through the pixel that sees the point (2, 0, 0.3) hits the top cap.
  const Eigen::Matrix3d r = OpticalToBaseRotation(o.mounting);
  const Eigen::Vector3d p =
      r.transpose() * (Eigen::Vector3d(2.0, 0.0, 0.3) - LeftCameraCentre(o.mounting));
  const double u = o.camera.cx_px + o.camera.focal_px * p.x() / p.z();
  const double v = o.camera.cy_px + o.camera.focal_px * p.y() / p.z();
  const int iu = static_cast<int>(std::lround(u));
  const int iv = static_cast<int>(std::lround(v));
  EXPECT_EQ(LabelAt(f, iu, iv), kLabelObstacleBase);
  // The cap is a floor 0.3 m below the camera: depth h' / (sin(pitch) +
  // cos(pitch) (v - cy) / f) with h' = 0.3 m.
  const double depth =
      0.3 / (std::sin(0.3) + std::cos(0.3) * (iv - o.camera.cy_px) / o.camera.focal_px);
  EXPECT_NEAR(DispAt(f, iu, iv), Fb(o) / depth, kPrecision);
  EXPECT_NEAR(DispAt(f, iu, iv), Fb(o) / p.z(), 0.25);
}

TEST(SceneObstacleTest, NearestSurfaceWins) {
  SceneOptions o = testing::DemoCameraScene(0.0);
  o.boxes.push_back(MakeBox(4.0, 0.0, 0.4, 2.0, 1.0));  // wall behind
  o.cylinders.push_back(Cylinder{{2.0, 0.0}, 0.2, 0.5, {0.0, 0.0}});
  const Frame f = Scene(o).Render(0.0);
  EXPECT_EQ(LabelAt(f, 319, 280), kLabelObstacleBase + 1);  // cylinder in front
  EXPECT_NEAR(DispAt(f, 319, 280), Fb(o) / 1.8, 1e-3);
  EXPECT_EQ(LabelAt(f, 319, 200), kLabelObstacleBase);  // wall above it
  EXPECT_NEAR(DispAt(f, 319, 200), Fb(o) / 3.8, 1e-3);
}

TEST(SceneObstacleTest, ObstacleBeyondMaxRangeIsNoMatch) {
  SceneOptions o = testing::DemoCameraScene(0.0);
  o.boxes.push_back(MakeBox(9.0, 0.0, 1.0, 2.0, 2.0));
  o.max_range_m = 8.0;
  const Frame far = Scene(o).Render(0.0);
  EXPECT_EQ(LabelAt(far, 319, 200), kLabelNone);
  EXPECT_EQ(DispAt(far, 319, 200), 0.0f);
  o.max_range_m = 9.0;
  const Frame near = Scene(o).Render(0.0);
  EXPECT_EQ(LabelAt(near, 319, 200), kLabelObstacleBase);
  EXPECT_NEAR(DispAt(near, 319, 200), Fb(o) / 8.5, kPrecision);
}

TEST(SceneObstacleTest, ObstaclesBehindOrBesideTheCamera) {
  SceneOptions o = testing::DemoCameraScene(0.1);
  o.boxes.push_back(MakeBox(-2.0, 0.0, 0.5, 0.5, 1.0));  // behind: invisible
  const Frame behind = Scene(o).Render(0.0);
  EXPECT_EQ(cv::countNonZero(behind.label == kLabelObstacleBase), 0);
  // A long wall on the left reaching from behind the camera to 3 m ahead:
  // its corners straddle the camera plane, yet its face is rendered exactly.
  o.boxes[0] = MakeBox(0.5, 1.0, 5.0, 0.2, 1.0);
  const Frame beside = Scene(o).Render(0.0);
  EXPECT_GT(cv::countNonZero(beside.label == kLabelObstacleBase), 5000);
  // The face y = 0.9 m seen by pixel (u, v): depth z with lateral offset
  // X = (u - cx) z / f = -0.9 m along the optical x axis (pitch keeps x).
  const int u = 20;
  const double depth = 0.9 * 486.0 / (319.5 - u);
  int v = 0;
  while (v < 480 && LabelAt(beside, u, v) != kLabelObstacleBase) ++v;
  ASSERT_LT(v, 480);
  EXPECT_NEAR(DispAt(beside, u, v + 2), Fb(o) / depth, kPrecision);
}

TEST(SceneRayCastTest, RaysEnterTheNearFaceOfABoxAndACylinder) {
  SceneOptions o = testing::DemoCameraScene();
  o.boxes.push_back(MakeBox(3.0, 0.0, 0.4, 0.6, 1.0));
  o.cylinders.push_back(testing::MakeCylinder(5.0, 0.0, 0.5, 0.3));
  const std::vector<Body> bodies = BodiesAt(o, 0.0);
  ASSERT_EQ(bodies.size(), 2u);
  const Eigen::Vector3d origin(0.0, 0.0, 0.5);
  EXPECT_NEAR(Intersect(bodies[0], origin, Eigen::Vector3d::UnitX()), 2.8, 1e-12);
  EXPECT_EQ(Intersect(bodies[0], origin, -Eigen::Vector3d::UnitX()),
            std::numeric_limits<double>::infinity());
  // Above the cylinder's top: down through the cap.
  EXPECT_NEAR(Intersect(bodies[1], Eigen::Vector3d(5.0, 0.0, 1.0), -Eigen::Vector3d::UnitZ()), 0.7,
              1e-12);
  EXPECT_NEAR(Intersect(bodies[1], Eigen::Vector3d(0.0, 0.0, 0.2), Eigen::Vector3d::UnitX()), 4.5,
              1e-12);
  // Wholly behind the camera: an empty screen rectangle.
  SceneOptions behind = testing::DemoCameraScene();
  behind.boxes.push_back(MakeBox(-2.0, 0.0, 0.5, 0.5, 1.0));
  const View view = MakeView(behind.camera, OpticalToBaseRotation(behind.mounting),
                             LeftCameraCentre(behind.mounting));
  const PixelRect r = ScreenRect(BodiesAt(behind, 0.0)[0], view, behind.camera);
  EXPECT_TRUE(r.left > r.right || r.top > r.bottom);
}

}  // namespace
}  // namespace xhmap::scene
