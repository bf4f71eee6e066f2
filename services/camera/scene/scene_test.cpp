#include "services/camera/scene/scene.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/camera/scene/scene_testing.h"
#include "services/common/geometry/angles.h"

namespace xhmap::scene {
namespace {

using testing::Bilinear;
using testing::DispAt;
using testing::Fb;
using testing::LabelAt;
using testing::MakeBox;

constexpr double kPrecision = 1e-3;  // [px] disparities are stored as float

// True when the disparities around the 2x2 block at (u0, v0) lie on one plane
// (vanishing second differences), i.e. the block does not straddle a face edge.
bool OnOnePlane(const cv::Mat& d, int u0, int v0) {
  constexpr double kFlat = 1e-3;
  for (int v = v0; v <= v0 + 1; ++v) {
    for (int u = u0; u <= u0 + 1; ++u) {
      if (u < 1 || v < 1 || u + 1 >= d.cols || v + 1 >= d.rows) return false;
      const double c = d.at<float>(v, u);
      if (std::abs(d.at<float>(v, u - 1) + d.at<float>(v, u + 1) - 2.0 * c) > kFlat ||
          std::abs(d.at<float>(v - 1, u) + d.at<float>(v + 1, u) - 2.0 * c) > kFlat) {
        return false;
      }
    }
  }
  return true;
}

// --- Geometry helpers ---------------------------------------------------------

TEST(SceneGeometryTest, OpticalAxesFollowTheMountingSigns) {
  // Unrotated: optical z forward (base x), x right (-y), y down (-z).
  const Eigen::Matrix3d r0 = OpticalToBaseRotation({0.6, 0.0, 0.0});
  EXPECT_TRUE(r0.col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(r0.col(0).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(r0.col(1).isApprox(-Eigen::Vector3d::UnitZ()));
  // Pitch positive: the optical axis points below the horizon.
  const Eigen::Matrix3d pitched = OpticalToBaseRotation({0.6, 0.2, 0.0});
  EXPECT_NEAR(pitched.col(2).z(), -std::sin(0.2), kPrecision);
  EXPECT_NEAR(pitched.col(2).x(), std::cos(0.2), kPrecision);
  // Roll positive (left side up): the camera's right axis tilts down.
  const Eigen::Matrix3d rolled = OpticalToBaseRotation({0.6, 0.0, 0.2});
  EXPECT_NEAR(rolled.col(0).z(), -std::sin(0.2), kPrecision);
  EXPECT_TRUE(rolled.col(2).isApprox(Eigen::Vector3d::UnitX()));
  // The right camera sits a baseline to the right of the left one.
  const Eigen::Vector3d right =
      RightCameraCentre({{486.0, 0.12, 319.5, 239.5}, 640, 480}, {0.6, 0.0, 0.0});
  EXPECT_NEAR(right.y(), -0.12, kPrecision);
  EXPECT_NEAR(right.z(), 0.6, kPrecision);
}

// --- Floor ----------------------------------------------------------------------

class SceneFloorTest : public ::testing::TestWithParam<double> {};

TEST_P(SceneFloorTest, FloorMatchesTheAnalyticLineAndDepth) {
  const double pitch = GetParam();
  const SceneOptions o = testing::DemoCameraScene(pitch);
  const Frame f = Scene(o).Render(0.0);
  const double f_px = o.camera.focal_px, b = o.camera.baseline_m, h = o.mounting.height_m;
  const double cy = o.camera.cy_px;
  int floor_pixels = 0;
  for (int v = 0; v < o.camera.height; ++v) {
    // Depth along the optical axis of the floor seen by row v (roll 0):
    // h = z (sin(pitch) + cos(pitch) (v - cy) / f).
    const double denom = std::sin(pitch) + std::cos(pitch) * (v - cy) / f_px;
    const double depth = denom > 0.0 ? h / denom : -1.0;
    for (int u = 0; u < o.camera.width; u += 13) {
      const float d = DispAt(f, u, v);
      if (depth > 0.0 && depth < o.max_range_m * (1.0 - 1e-6)) {
        ASSERT_EQ(LabelAt(f, u, v), kLabelFloor) << "u " << u << " v " << v;
        ASSERT_NEAR(d, f_px * b / depth, kPrecision * d) << "u " << u << " v " << v;
        // v_floor(d) = cy - f tan(pitch) + d h / (B cos(pitch)).
        const double v_floor = cy - f_px * std::tan(pitch) + d * h / (b * std::cos(pitch));
        ASSERT_NEAR(v_floor, v, 1e-2) << "u " << u << " d " << d;
        ++floor_pixels;
      } else if (depth < 0.0 || depth > o.max_range_m * (1.0 + 1e-6)) {
        // Above the horizon or too far: no match.
        ASSERT_EQ(d, 0.0f) << "u " << u << " v " << v;
        ASSERT_EQ(LabelAt(f, u, v), kLabelNone) << "u " << u << " v " << v;
      }
    }
  }
  EXPECT_GT(floor_pixels, 5000);
}

INSTANTIATE_TEST_SUITE_P(Pitches, SceneFloorTest, ::testing::Values(0.0, 0.1, -0.05, 0.3));

TEST(SceneFloorTest, MaxRangeCutsTheFloor) {
  SceneOptions o = testing::DemoCameraScene(0.1);
  o.max_range_m = 3.0;
  const Frame f = Scene(o).Render(0.0);
  double min_d = 1e9;
  for (int v = 0; v < f.disparity.rows; ++v) {
    for (int u = 0; u < f.disparity.cols; ++u) {
      const float d = DispAt(f, u, v);
      if (d > 0.0f) min_d = std::min(min_d, double(d));
    }
  }
  EXPECT_GE(min_d, Fb(o) / 3.0 - kPrecision);
  // The floor reaches the cut: one row changes disparity by B cos(pitch) / h.
  EXPECT_LT(min_d, Fb(o) / 3.0 + 0.12 * std::cos(0.1) / 0.6 + kPrecision);
}

// --- Roll ---------------------------------------------------------------------------

TEST(SceneRollTest, RolledFrameIsTheLevelFrameRotatedAboutThePrincipalPoint) {
  constexpr double kPitch = 0.1;
  const double roll = 10.0 * geometry::kRadPerDeg;
  SceneOptions level = testing::DemoCameraScene(kPitch, 0.0);
  level.boxes.push_back(MakeBox(2.5, 0.4, 0.4, 0.4, 0.8));
  level.boxes.push_back(MakeBox(3.5, -0.8, 0.6, 0.3, 1.2, 0.3));
  SceneOptions rolled = level;
  rolled.mounting.roll_rad = roll;
  const Frame f0 = Scene(level).Render(0.0);
  const Frame fr = Scene(rolled).Render(0.0);
  const geometry::StereoCamera& c = level.camera;
  const double cr = std::cos(roll), sr = std::sin(roll);
  int checked_floor = 0, checked_obstacle = 0;
  for (int vr = 20; vr < c.height - 20; vr += 7) {
    for (int ur = 20; ur < c.width - 20; ur += 7) {
      // Level-frame position of rolled pixel (ur, vr): roll positive (left
      // side up) turns the image content clockwise on screen.
      const double u = c.cx_px + cr * (ur - c.cx_px) - sr * (vr - c.cy_px);
      const double v = c.cy_px + sr * (ur - c.cx_px) + cr * (vr - c.cy_px);
      if (u < 1 || v < 1 || u > c.width - 2 || v > c.height - 2) continue;
      const int u0 = static_cast<int>(std::floor(u));
      const int v0 = static_cast<int>(std::floor(v));
      const std::uint16_t l = LabelAt(f0, u0, v0);
      if (LabelAt(f0, u0 + 1, v0) != l || LabelAt(f0, u0, v0 + 1) != l ||
          LabelAt(f0, u0 + 1, v0 + 1) != l) {
        continue;  // an edge between the four level pixels
      }
      ASSERT_EQ(LabelAt(fr, ur, vr), l) << "rolled pixel " << ur << ", " << vr;
      if (l == kLabelNone || !OnOnePlane(f0.disparity, u0, v0)) continue;
      // A plane has disparity affine in (u, v), so bilinear sampling of the
      // level frame is exact.
      ASSERT_NEAR(DispAt(fr, ur, vr), Bilinear(f0.disparity, u, v), kPrecision)
          << "rolled pixel " << ur << ", " << vr;
      ++(l == kLabelFloor ? checked_floor : checked_obstacle);
    }
  }
  EXPECT_GT(checked_floor, 1000);
  EXPECT_GT(checked_obstacle, 50);
  // Sign: with the left side up the camera's right looks further down, so on
  // one row the floor is nearer (larger disparity) on the right.
  EXPECT_GT(DispAt(fr, 600, 400), DispAt(fr, 40, 400) + 1.0);
}

// --- Roll motion ----------------------------------------------------------------------

TEST(SceneRollMotionTest, RollAtFollowsTheSine) {
  SceneOptions o = testing::DemoCameraScene(0.1, 0.05);
  const double amplitude = 5.0 * geometry::kRadPerDeg;
  EXPECT_EQ(Scene(o).RollAt(0.3), 0.05);  // no motion: the mounting's roll
  o.roll_motion = RollMotion{amplitude, 2.0, 0.0};
  const Scene scene(o);
  // 2 Hz: a quarter period is 0.125 s.
  EXPECT_NEAR(scene.RollAt(0.0), 0.05, 1e-12);
  EXPECT_NEAR(scene.RollAt(0.125), 0.05 + amplitude, 1e-12);
  EXPECT_NEAR(scene.RollAt(0.25), 0.05, 1e-12);
  EXPECT_NEAR(scene.RollAt(0.375), 0.05 - amplitude, 1e-12);
  EXPECT_NEAR(scene.RollAt(1.125), 0.05 + amplitude, 1e-12);
  EXPECT_NEAR(scene.RollAt(1.0 / 12.0), 0.05 + amplitude * std::sqrt(3.0) / 2.0, 1e-12);
  o.roll_motion.phase_rad = 0.5 * geometry::kPi;
  EXPECT_NEAR(Scene(o).RollAt(0.0), 0.05 + amplitude, 1e-12);
  EXPECT_NEAR(Scene(o).RollAt(0.25), 0.05 - amplitude, 1e-12);
  EXPECT_NEAR(scene.Render(0.125).roll_rad, 0.05 + amplitude, 1e-12);
}

TEST(SceneRollMotionTest, FrameEqualsAStaticSceneAtThatRoll) {
  SceneOptions o = testing::DemoCameraScene(0.1, 0.02);
  o.boxes.push_back(MakeBox(2.5, 0.4, 0.4, 0.4, 0.8));
  o.cylinders.push_back(testing::MakeCylinder(4.0, -0.6, 0.3, 1.0));
  o.ground.segments = {FloorSegment{3.0, 5.0 * geometry::kRadPerDeg, 0.0}};
  o.noise = NoiseOptions{0.2, 0.02, 2.0, 7};
  o.roll_motion = RollMotion{5.0 * geometry::kRadPerDeg, 2.0, 0.3};
  const Scene moving(o);
  const Frame at_quarter = moving.Render(0.125);
  for (const double t : {0.0, 0.125, 0.31}) {
    SCOPED_TRACE(t);
    SceneOptions still = o;
    still.roll_motion = RollMotion{};
    still.mounting.roll_rad = moving.RollAt(t);
    const Frame a = moving.Render(t, true);
    const Frame b = Scene(still).Render(t, true);
    EXPECT_EQ(a.roll_rad, b.roll_rad);
    EXPECT_EQ(cv::countNonZero(a.label != b.label), 0);
    EXPECT_EQ(cv::norm(a.disparity, b.disparity, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(a.right, b.right, cv::NORM_INF), 0.0);
  }
  // The roll does change the frame: at 0.375 s it is 10 deg from 0.125 s.
  const Frame at_three_quarters = moving.Render(0.375);
  EXPECT_GT(cv::countNonZero(at_quarter.label != at_three_quarters.label), 1000);
}

TEST(SceneRollMotionTest, RefusesMotionOutOfBounds) {
  const auto valid = [](double amplitude_deg, double frequency_hz, double phase_rad = 0.0) {
    SceneOptions o = testing::DemoCameraScene(0.1);
    o.roll_motion = RollMotion{amplitude_deg * geometry::kRadPerDeg, frequency_hz, phase_rad};
    try {
      ValidateSceneOptions(o);
      return true;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("roll_motion."), std::string::npos) << e.what();
      return false;
    }
  };
  EXPECT_TRUE(valid(29.9, 2.0));
  EXPECT_FALSE(valid(30.0, 2.0));
  EXPECT_TRUE(valid(0.0, 0.0));
  EXPECT_FALSE(valid(-0.1, 2.0));
  EXPECT_TRUE(valid(5.0, 50.0));
  EXPECT_FALSE(valid(5.0, 50.01));
  EXPECT_FALSE(valid(5.0, -0.01));
  EXPECT_FALSE(valid(5.0, 2.0, std::nan("")));
  // The right camera stays above the floor over the whole roll range: its
  // height is h - B sin(roll) at pitch 0.
  const auto low_camera = [](double height_m, double roll_deg, double amplitude_deg) {
    SceneOptions o = testing::DemoCameraScene(0.0, roll_deg * geometry::kRadPerDeg);
    o.mounting.height_m = height_m;
    o.roll_motion = RollMotion{amplitude_deg * geometry::kRadPerDeg, 1.0, 0.0};
    return o;
  };
  EXPECT_NO_THROW(ValidateSceneOptions(low_camera(0.05, 20.0, 4.0)));
  EXPECT_THROW(ValidateSceneOptions(low_camera(0.05, 20.0, 10.0)), std::invalid_argument);
  // 65 to 95 deg: lowest at 90 deg, between the ends.
  EXPECT_NO_THROW(ValidateSceneOptions(low_camera(0.1201, 80.0, 15.0)));
  EXPECT_THROW(ValidateSceneOptions(low_camera(0.1197, 80.0, 15.0)), std::invalid_argument);
}

// --- Motion -------------------------------------------------------------------------

TEST(SceneMotionTest, GroundTruthAndRenderingFollowVelocity) {
  SceneOptions o = testing::DemoCameraScene(0.0);
  Box b = MakeBox(2.0, -0.4, 0.4, 0.4, 1.0);
  b.velocity_mps = {0.5, 0.2};
  o.boxes.push_back(b);
  Cylinder c{{4.0, 1.0}, 0.2, 0.6, {-0.25, 0.0}};
  o.cylinders.push_back(c);
  const Scene scene(o);
  const Frame f0 = scene.Render(0.0);
  const Frame f2 = scene.Render(2.0);
  ASSERT_EQ(f2.obstacles.size(), 2u);
  EXPECT_EQ(f2.obstacles[0].index, 0);
  EXPECT_EQ(f2.obstacles[1].index, 1);
  EXPECT_NEAR(f2.obstacles[0].center_m.x(), 3.0, 1e-12);
  EXPECT_NEAR(f2.obstacles[0].center_m.y(), 0.0, 1e-12);
  EXPECT_NEAR(f2.obstacles[1].center_m.x(), 3.5, 1e-12);
  EXPECT_NEAR(f2.obstacles[1].center_m.y(), 1.0, 1e-12);
  EXPECT_NEAR(f2.obstacles[0].velocity_mps.x(), 0.5, 1e-12);
  EXPECT_NEAR(f2.obstacles[1].footprint_m.x(), 0.4, 1e-12);
  EXPECT_NEAR(f2.obstacles[0].height_m, 1.0, 1e-12);
  EXPECT_NEAR(f2.time_s, 2.0, 1e-12);
  // At t = 2 s the box is straight ahead at x = 3 m.
  EXPECT_NEAR(DispAt(f2, 319, 240), Fb(o) / 2.8, kPrecision);
  // Leftmost and rightmost columns of the box on row 240.
  const auto span = [](const Frame& f, int v) {
    int lo = f.label.cols, hi = -1;
    for (int u = 0; u < f.label.cols; ++u) {
      if (LabelAt(f, u, v) == kLabelObstacleBase) {
        lo = std::min(lo, u);
        hi = std::max(hi, u);
      }
    }
    return std::make_pair(lo, hi);
  };
  // Straight ahead: symmetric about cx = 319.5, half width f 0.2 / 2.8.
  const auto s2 = span(f2, 240);
  EXPECT_EQ(s2.first + s2.second, 639);
  EXPECT_EQ(s2.second, static_cast<int>(std::floor(319.5 + 486.0 * 0.2 / 2.8)));
  // At t = 0 it stood at y = -0.4 m (right of the axis): its front face
  // (x = 1.8 m) spans y in [-0.6, -0.2] and its left side face is seen from
  // x = 1.8 m to 2.2 m.
  const auto s0 = span(f0, 240);
  EXPECT_EQ(s0.second, static_cast<int>(std::floor(319.5 + 486.0 * 0.6 / 1.8)));
  EXPECT_EQ(s0.first, static_cast<int>(std::ceil(319.5 + 486.0 * 0.2 / 2.2)));
  EXPECT_NEAR(DispAt(f0, 427, 240), Fb(o) / 1.8, kPrecision);
}

// --- Options --------------------------------------------------------------------------

TEST(SceneValidateTest, RefusesUnusableOptions) {
  EXPECT_NO_THROW(ValidateSceneOptions(testing::DemoCameraScene()));
  SceneOptions o = testing::DemoCameraScene();
  o.camera.focal_px = 0.0;
  EXPECT_THROW(Scene{o}, std::invalid_argument);
  o = testing::DemoCameraScene();
  o.mounting.height_m = -0.1;
  EXPECT_THROW(ValidateSceneOptions(o), std::invalid_argument);
  o = testing::DemoCameraScene();
  o.boxes.push_back(MakeBox(2.0, 0.0, 0.4, -0.4, 1.0));
  EXPECT_THROW(ValidateSceneOptions(o), std::invalid_argument);
  o = testing::DemoCameraScene();
  o.noise.dropout_fraction = 1.5;
  EXPECT_THROW(ValidateSceneOptions(o), std::invalid_argument);
  o = testing::DemoCameraScene();
  o.cylinders.push_back(Cylinder{{2.0, 0.0}, 0.0, 1.0, {0.0, 0.0}});
  EXPECT_THROW(ValidateSceneOptions(o), std::invalid_argument);
}

TEST(SceneGroundTruthTest, FootprintOfATurnedBox) {
  SceneOptions o = testing::DemoCameraScene();
  o.boxes.push_back(MakeBox(2.0, 0.0, 0.4, 0.2, 0.5, 90.0 * geometry::kRadPerDeg));
  o.boxes.push_back(MakeBox(2.0, 1.0, 0.4, 0.4, 0.5, 45.0 * geometry::kRadPerDeg));
  const std::vector<GroundTruthObstacle> g = GroundTruthAt(o, 0.0);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_NEAR(g[0].footprint_m.x(), 0.2, 1e-12);
  EXPECT_NEAR(g[0].footprint_m.y(), 0.4, 1e-12);
  EXPECT_NEAR(g[1].footprint_m.x(), 0.4 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(g[1].footprint_m.y(), 0.4 * std::sqrt(2.0), 1e-12);
}

}  // namespace
}  // namespace xhmap::scene
