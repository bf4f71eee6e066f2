#include "services/camera/scene/scene.h"
#include "services/common/geometry/angles.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

namespace xhmap::scene {
namespace {

constexpr double kPrecision = 1e-3;  // [px] disparities are stored as float
constexpr double kDegToRad = geometry::kRadPerDeg;

// The demo camera at 0.6 m, no noise, no obstacles.
SceneOptions PlainOptions(double pitch_rad = 0.0, double roll_rad = 0.0) {
  SceneOptions o;
  o.camera = geometry::StereoCamera{486.0, 0.12, 319.5, 239.5, 640, 480};
  o.mounting.height_m = 0.6;
  o.mounting.pitch_rad = pitch_rad;
  o.mounting.roll_rad = roll_rad;
  o.max_range_m = 20.0;
  return o;
}

Box MakeBox(double x, double y, double sx, double sy, double sz, double yaw_rad = 0.0) {
  Box b;
  b.center_m = {x, y};
  b.size_m = {sx, sy, sz};
  b.yaw_rad = yaw_rad;
  return b;
}

double Fb(const SceneOptions& o) { return o.camera.focal_px * o.camera.baseline_m; }

std::uint16_t LabelAt(const Frame& f, int u, int v) { return f.label.at<std::uint16_t>(v, u); }
float DispAt(const Frame& f, int u, int v) { return f.disparity.at<float>(v, u); }

// Bilinear sample of a float or 8-bit image at (u, v).
double Bilinear(const cv::Mat& m, double u, double v) {
  const int u0 = static_cast<int>(std::floor(u));
  const int v0 = static_cast<int>(std::floor(v));
  const double a = u - u0;
  const double b = v - v0;
  const auto at = [&](int uu, int vv) {
    return m.type() == CV_32FC1 ? double(m.at<float>(vv, uu)) : double(m.at<std::uint8_t>(vv, uu));
  };
  return (1 - b) * ((1 - a) * at(u0, v0) + a * at(u0 + 1, v0)) +
         b * ((1 - a) * at(u0, v0 + 1) + a * at(u0 + 1, v0 + 1));
}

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
      RightCameraCentre({486.0, 0.12, 319.5, 239.5, 640, 480}, {0.6, 0.0, 0.0});
  EXPECT_NEAR(right.y(), -0.12, kPrecision);
  EXPECT_NEAR(right.z(), 0.6, kPrecision);
}

// --- Floor ----------------------------------------------------------------------

class SceneFloorTest : public ::testing::TestWithParam<double> {};

TEST_P(SceneFloorTest, FloorMatchesTheAnalyticLineAndDepth) {
  const double pitch = GetParam();
  const SceneOptions o = PlainOptions(pitch);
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
  SceneOptions o = PlainOptions(0.1);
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

// --- Boxes and cylinders ----------------------------------------------------------

TEST(SceneObstacleTest, BoxStraightAheadShowsItsFrontFace) {
  SceneOptions o = PlainOptions(0.0);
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
  int columns = 0;
  for (int u = 0; u < o.camera.width; ++u) {
    const double offset = std::abs(u - o.camera.cx_px);
    const bool on = LabelAt(f, u, 240) == kLabelObstacleBase;
    if (offset < half_width - 0.5) {
      EXPECT_TRUE(on) << "u " << u;
    }
    if (offset > half_width + 0.5) {
      EXPECT_FALSE(on) << "u " << u;
    }
    columns += on;
  }
  const int expected = 2 * static_cast<int>(std::floor(half_width + 0.5));  // cx is a half pixel
  EXPECT_EQ(columns, expected);
}

TEST(SceneObstacleTest, YawTurnsTheBox) {
  // A box turned by 90 degrees is the same as one with its sizes swapped.
  SceneOptions a = PlainOptions(0.1);
  a.boxes.push_back(MakeBox(2.5, 0.3, 0.6, 0.3, 0.5, 90.0 * kDegToRad));
  SceneOptions b = PlainOptions(0.1);
  b.boxes.push_back(MakeBox(2.5, 0.3, 0.3, 0.6, 0.5));
  const Frame fa = Scene(a).Render(0.0);
  const Frame fb = Scene(b).Render(0.0);
  EXPECT_EQ(cv::countNonZero(fa.label != fb.label), 0);
  EXPECT_LT(cv::norm(fa.disparity, fb.disparity, cv::NORM_INF), kPrecision);
  // Turned 45 degrees, the corner points at the camera from depth
  // x_c = x - sx / sqrt(2); the faces recede at 45 degrees, so the ray of
  // column u sees depth z = x_c + |u - cx| z / f.
  SceneOptions c = PlainOptions(0.0);
  c.boxes.push_back(MakeBox(3.0, 0.0, 0.4, 0.4, 1.0, 45.0 * kDegToRad));
  const Frame fc = Scene(c).Render(0.0);
  const double corner = 3.0 - 0.4 / std::sqrt(2.0);
  for (const int u : {300, 319, 320, 335}) {
    const double z = corner / (1.0 - std::abs(u - c.camera.cx_px) / c.camera.focal_px);
    EXPECT_NEAR(DispAt(fc, u, 240), Fb(c) / z, kPrecision) << "u " << u;
  }
}

TEST(SceneObstacleTest, CylinderStraightAhead) {
  SceneOptions o = PlainOptions(0.0);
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
  for (int u = 0; u < o.camera.width; ++u) {
    const double offset = std::abs(u - o.camera.cx_px);
    const bool on = LabelAt(f, u, 240) == kLabelObstacleBase;
    if (offset < half_width - 0.5) {
      EXPECT_TRUE(on) << "u " << u;
    }
    if (offset > half_width + 0.5) {
      EXPECT_FALSE(on) << "u " << u;
    }
  }
}

TEST(SceneObstacleTest, CylinderTopIsSeenFromAbove) {
  SceneOptions o = PlainOptions(0.3);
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
  SceneOptions o = PlainOptions(0.0);
  o.boxes.push_back(MakeBox(4.0, 0.0, 0.4, 2.0, 1.0));  // wall behind
  o.cylinders.push_back(Cylinder{{2.0, 0.0}, 0.2, 0.5, {0.0, 0.0}});
  const Frame f = Scene(o).Render(0.0);
  EXPECT_EQ(LabelAt(f, 319, 280), kLabelObstacleBase + 1);  // cylinder in front
  EXPECT_NEAR(DispAt(f, 319, 280), Fb(o) / 1.8, 1e-3);
  EXPECT_EQ(LabelAt(f, 319, 200), kLabelObstacleBase);  // wall above it
  EXPECT_NEAR(DispAt(f, 319, 200), Fb(o) / 3.8, 1e-3);
}

TEST(SceneObstacleTest, ObstacleBeyondMaxRangeIsNoMatch) {
  SceneOptions o = PlainOptions(0.0);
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
  SceneOptions o = PlainOptions(0.1);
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

// --- Roll ---------------------------------------------------------------------------

TEST(SceneRollTest, RolledFrameIsTheLevelFrameRotatedAboutThePrincipalPoint) {
  constexpr double kPitch = 0.1;
  const double roll = 10.0 * kDegToRad;
  SceneOptions level = PlainOptions(kPitch, 0.0);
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

// --- Motion -------------------------------------------------------------------------

TEST(SceneMotionTest, GroundTruthAndRenderingFollowVelocity) {
  SceneOptions o = PlainOptions(0.0);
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

// --- Noise and determinism ----------------------------------------------------------

TEST(SceneNoiseTest, SameSeedSameFramesAnyOrder) {
  SceneOptions o = PlainOptions(0.1);
  o.boxes.push_back(MakeBox(2.5, 0.4, 0.4, 0.4, 0.8));
  o.noise = NoiseOptions{0.3, 0.05, 3.0, 42};
  const Frame a1 = Scene(o).Render(0.5, true);
  const Scene other(o);
  other.Render(0.0, true);
  const Frame a2 = other.Render(0.5, true);
  EXPECT_EQ(cv::norm(a1.disparity, a2.disparity, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a1.left, a2.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a1.right, a2.right, cv::NORM_INF), 0.0);
  o.noise.seed = 43;
  const Frame b = Scene(o).Render(0.5, true);
  EXPECT_GT(cv::norm(a1.disparity, b.disparity, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a1.left, b.left, cv::NORM_INF), 0.0);
  // Another time gives other noise.
  const Frame c = other.Render(0.6, false);
  EXPECT_GT(cv::norm(a1.disparity, c.disparity, cv::NORM_INF), 0.0);
}

TEST(SceneNoiseTest, DisparityNoiseHasTheConfiguredSigmaAndDropouts) {
  SceneOptions exact = PlainOptions(0.1);
  SceneOptions noisy = exact;
  constexpr double kSigma = 0.5;
  constexpr double kDropout = 0.1;
  noisy.noise = NoiseOptions{kSigma, kDropout, 0.0, 7};
  const Frame fe = Scene(exact).Render(1.0);
  const Frame fn = Scene(noisy).Render(1.0);
  EXPECT_EQ(cv::countNonZero(fe.label != fn.label), 0);  // labels before noise
  int valid = 0, dropped = 0, within_sigma = 0;
  double sum = 0.0, sum2 = 0.0;
  for (int v = 0; v < fe.disparity.rows; ++v) {
    for (int u = 0; u < fe.disparity.cols; ++u) {
      const float d = DispAt(fe, u, v);
      if (d <= 0.0f) {
        ASSERT_EQ(DispAt(fn, u, v), 0.0f);  // no match stays no match
        continue;
      }
      ++valid;
      const float dn = DispAt(fn, u, v);
      if (dn == 0.0f) {
        ++dropped;
        continue;
      }
      sum += dn - d;
      sum2 += (dn - d) * (dn - d);
      within_sigma += std::abs(dn - d) < kSigma;
    }
  }
  ASSERT_GT(valid, 100000);
  const int kept = valid - dropped;
  const double mean = sum / kept;
  const double sigma = std::sqrt(sum2 / kept - mean * mean);
  EXPECT_NEAR(double(dropped) / valid, kDropout, 0.005);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(sigma, kSigma, 0.01);
  // Gaussian shape: 68.27 % within one sigma.
  EXPECT_NEAR(double(within_sigma) / kept, 0.6827, 0.005);
}

TEST(SceneNoiseTest, ImageNoiseHasTheConfiguredSigma) {
  SceneOptions exact = PlainOptions(0.1);
  SceneOptions noisy = exact;
  constexpr double kSigma = 3.0;
  noisy.noise.image_sigma = kSigma;
  const Frame fe = Scene(exact).Render(0.0, true);
  const Frame fn = Scene(noisy).Render(0.0, true);
  for (const bool left : {true, false}) {
    const cv::Mat& e = left ? fe.left : fe.right;
    const cv::Mat& n = left ? fn.left : fn.right;
    double sum = 0.0, sum2 = 0.0;
    int count = 0;
    for (int v = 0; v < e.rows; ++v) {
      for (int u = 0; u < e.cols; ++u) {
        const int g = e.at<std::uint8_t>(v, u);
        if (g < 20 || g > 235) continue;  // away from clamping
        const double diff = n.at<std::uint8_t>(v, u) - g;
        sum += diff;
        sum2 += diff * diff;
        ++count;
      }
    }
    ASSERT_GT(count, 100000);
    const double mean = sum / count;
    // Rounding to grey levels adds 1/12 to the variance.
    EXPECT_NEAR(std::sqrt(sum2 / count - mean * mean), std::sqrt(kSigma * kSigma + 1.0 / 12.0),
                0.05)
        << (left ? "left" : "right");
    EXPECT_NEAR(mean, 0.0, 0.05);
  }
  // The two views get independent noise.
  cv::Mat dl, dr;
  cv::subtract(fn.left, fe.left, dl, cv::noArray(), CV_16S);
  cv::subtract(fn.right, fe.right, dr, cv::noArray(), CV_16S);
  EXPECT_GT(cv::norm(dl, dr, cv::NORM_L1), 0.0);
}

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
  SceneOptions o = PlainOptions(0.1);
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

TEST(SceneImageTest, TextureHasContrastForBlockMatching) {
  SceneOptions o = PlainOptions(0.1);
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
  Frame f = Scene(PlainOptions()).Render(0.0, true);
  ASSERT_FALSE(f.left.empty());
  Scene(PlainOptions()).RenderInto(0.0, false, f);
  EXPECT_TRUE(f.left.empty());
  EXPECT_TRUE(f.right.empty());
  EXPECT_EQ(f.disparity.type(), CV_32FC1);
  EXPECT_EQ(f.label.type(), CV_16UC1);
}

// --- Options --------------------------------------------------------------------------

TEST(SceneValidateTest, RefusesUnusableOptions) {
  EXPECT_NO_THROW(ValidateSceneOptions(PlainOptions()));
  SceneOptions o = PlainOptions();
  o.camera.focal_px = 0.0;
  EXPECT_THROW(Scene{o}, std::invalid_argument);
  o = PlainOptions();
  o.mounting.height_m = -0.1;
  EXPECT_THROW(ValidateSceneOptions(o), std::invalid_argument);
  o = PlainOptions();
  o.boxes.push_back(MakeBox(2.0, 0.0, 0.4, -0.4, 1.0));
  EXPECT_THROW(ValidateSceneOptions(o), std::invalid_argument);
  o = PlainOptions();
  o.noise.dropout_fraction = 1.5;
  EXPECT_THROW(ValidateSceneOptions(o), std::invalid_argument);
  o = PlainOptions();
  o.cylinders.push_back(Cylinder{{2.0, 0.0}, 0.0, 1.0, {0.0, 0.0}});
  EXPECT_THROW(ValidateSceneOptions(o), std::invalid_argument);
}

TEST(SceneGroundTruthTest, FootprintOfATurnedBox) {
  SceneOptions o = PlainOptions();
  o.boxes.push_back(MakeBox(2.0, 0.0, 0.4, 0.2, 0.5, 90.0 * kDegToRad));
  o.boxes.push_back(MakeBox(2.0, 1.0, 0.4, 0.4, 0.5, 45.0 * kDegToRad));
  const std::vector<GroundTruthObstacle> g = GroundTruthAt(o, 0.0);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_NEAR(g[0].footprint_m.x(), 0.2, 1e-12);
  EXPECT_NEAR(g[0].footprint_m.y(), 0.4, 1e-12);
  EXPECT_NEAR(g[1].footprint_m.x(), 0.4 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(g[1].footprint_m.y(), 0.4 * std::sqrt(2.0), 1e-12);
}

}  // namespace
}  // namespace xhmap::scene
