#include "services/camera/scene/floor.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_testing.h"
#include "services/common/geometry/angles.h"

namespace xhmap::scene {
namespace {

using geometry::kRadPerDeg;
using testing::DispAt;
using testing::Fb;
using testing::LabelAt;
using testing::MakeBox;

constexpr double kPrecision = 1e-9;      // [m] heights computed in double
constexpr double kDispPrecision = 1e-3;  // [px] disparities are stored as float
const double kTan5 = std::tan(5.0 * kRadPerDeg);

GroundOptions Ramp(double start_x_m, double slope_rad, double step_m = 0.0) {
  GroundOptions g;
  g.segments.push_back(FloorSegment{start_x_m, slope_rad, step_m});
  return g;
}

// The point in base_link [m] that pixel (u, v) of the left camera sees, from
// its disparity.
Eigen::Vector3d PointAt(const SceneOptions& o, const Frame& f, int u, int v) {
  const double depth = Fb(o) / DispAt(f, u, v);
  const Eigen::Vector3d ray((u - o.camera.cx_px) / o.camera.focal_px,
                            (v - o.camera.cy_px) / o.camera.focal_px, 1.0);
  geometry::CameraMounting m = o.mounting;
  m.roll_rad = f.roll_rad;
  return LeftCameraCentre(m) + depth * (OpticalToBaseRotation(m) * ray);
}

// With pitch and roll 0, the ray of row v falls by k = (v - cy) / f per metre
// along x, and the optical depth is x.
double RowSlope(const SceneOptions& o, int v) { return (v - o.camera.cy_px) / o.camera.focal_px; }

// --- Height of the floor ------------------------------------------------------------

TEST(FloorHeightTest, FollowsSegmentsStepsCrossSlopeAndEnd) {
  GroundOptions g;
  g.segments = {FloorSegment{3.0, 5.0 * kRadPerDeg, 0.0}, FloorSegment{5.0, 0.0, 0.12},
                FloorSegment{6.0, -10.0 * kRadPerDeg, -0.05}};
  g.cross_slope_rad = 2.0 * kRadPerDeg;
  g.end_x_m = 8.0;
  const double tan2 = std::tan(2.0 * kRadPerDeg);
  const double tan10 = std::tan(10.0 * kRadPerDeg);
  EXPECT_NEAR(FloorHeightAt(g, -4.0, 0.0), 0.0, kPrecision);
  EXPECT_NEAR(FloorHeightAt(g, 2.9, 1.5), 1.5 * tan2, kPrecision);
  EXPECT_NEAR(FloorHeightAt(g, 4.0, 0.0), kTan5, kPrecision);
  EXPECT_NEAR(FloorHeightAt(g, 4.999, -1.0), 1.999 * kTan5 - tan2, kPrecision);
  // At a step's start the height is the one after it.
  EXPECT_NEAR(FloorHeightAt(g, 5.0, 0.0), 2.0 * kTan5 + 0.12, kPrecision);
  EXPECT_NEAR(FloorHeightAt(g, 7.0, 0.0), 2.0 * kTan5 + 0.07 - tan10, kPrecision);
  EXPECT_NEAR(FloorHeightAt(g, 8.0, 0.0), 2.0 * kTan5 + 0.07 - 2.0 * tan10, kPrecision);
  EXPECT_TRUE(std::isnan(FloorHeightAt(g, 8.001, 0.0)));
  // Obstacles beyond the end stand where the floor would have gone on.
  EXPECT_NEAR(BaseHeightAt(g, 9.0, 1.0), 2.0 * kTan5 + 0.07 - 3.0 * tan10 + tan2, kPrecision);
  EXPECT_NEAR(BaseHeightAt(g, 4.0, 0.0), FloorHeightAt(g, 4.0, 0.0), kPrecision);
}

// --- Ray casting --------------------------------------------------------------------

TEST(FloorRayCastTest, RaysFromAnywhereHitPlanesAndFaces) {
  GroundOptions g = Ramp(3.0, 0.0, 0.12);
  g.cross_slope_rad = 5.0 * kRadPerDeg;
  const Floor floor(g);
  EXPECT_FALSE(floor.flat());
  EXPECT_TRUE(Floor(GroundOptions{}).flat());
  // Straight down from 0.6 m at y = 1 m (the left side, raised) and y = -1 m.
  const Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(floor.Intersect({1.0, 1.0, 0.6}, down), 0.6 - kTan5, kPrecision);
  EXPECT_NEAR(floor.Intersect({1.0, -1.0, 0.6}, down), 0.6 + kTan5, kPrecision);
  EXPECT_NEAR(floor.Intersect({4.0, -1.0, 0.6}, down), 0.6 - 0.12 + kTan5, kPrecision);
  // Level rays at y = 1 m meet the kerb's face between its heights there,
  // kTan5 to 0.12 + kTan5, and pass above it higher up.
  const Eigen::Vector3d ahead = Eigen::Vector3d::UnitX();
  EXPECT_NEAR(floor.Intersect({0.0, 1.0, kTan5 + 0.06}, ahead), 3.0, kPrecision);
  EXPECT_NEAR(floor.Intersect({-1.0, 1.0, kTan5 + 0.119}, ahead), 4.0, kPrecision);
  EXPECT_EQ(floor.Intersect({0.0, 1.0, kTan5 + 0.121}, ahead),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(floor.Intersect({0.0, 1.0, 0.6}, Eigen::Vector3d(1.0, 0.0, 0.1)),
            std::numeric_limits<double>::infinity());
  // Step faces and planes are hit in front of the origin only.
  EXPECT_EQ(floor.Intersect({2.0, 1.0, kTan5 + 0.06}, -ahead),
            std::numeric_limits<double>::infinity());
  bool on_face = false;
  const Eigen::Vector3d n = floor.NormalAt({3.0, 1.0, kTan5 + 0.06}, &on_face);
  EXPECT_TRUE(on_face);
  EXPECT_NEAR(n.x(), -1.0, kPrecision);
  const Eigen::Vector3d up = floor.NormalAt({4.0, 1.0, kTan5 + 0.12}, &on_face);
  EXPECT_FALSE(on_face);
  EXPECT_NEAR(up.y(), -std::sin(5.0 * kRadPerDeg), kPrecision);
}

TEST(FloorRayCastTest, ARowOfRaysHitsWhereEachRayDoes) {
  GroundOptions g = Ramp(2.0, -6.0 * kRadPerDeg);
  g.segments.push_back(FloorSegment{3.5, 10.0 * kRadPerDeg, 0.15});
  g.cross_slope_rad = 4.0 * kRadPerDeg;
  g.end_x_m = 7.0;
  const Floor floor(g);
  const Eigen::Vector3d origin(0.1, -0.3, 0.7);
  const Eigen::Vector3d step(0.0, -0.004, 0.0);
  int hits = 0;
  for (const double down : {-0.3, -0.2, -0.15, -0.1, -0.05, 0.0}) {
    const Eigen::Vector3d first(1.0, 1.0, down);
    float depth[500];
    floor.IntersectRow(origin, first, step, 500, depth);
    for (int i = 0; i < 500; ++i) {
      const double t = floor.Intersect(origin, first + i * step);
      if (t == std::numeric_limits<double>::infinity()) {
        ASSERT_EQ(depth[i], std::numeric_limits<float>::infinity()) << down << " " << i;
      } else {
        ASSERT_NEAR(depth[i], t, 1e-6 * t) << down << " " << i;
        ++hits;
      }
    }
  }
  EXPECT_GT(hits, 1500);
}

TEST(FloorRayCastTest, RampUpAndDownDepthByHand) {
  for (const double slope : {5.0 * kRadPerDeg, -5.0 * kRadPerDeg}) {
    SCOPED_TRACE(slope);
    SceneOptions o = testing::DemoCameraScene(0.0);
    o.ground = Ramp(3.0, slope);
    const Frame f = Scene(o).Render(0.0);
    const double tan_s = std::tan(slope);
    // 0.6 - x k = (x - 3) tan(slope) on the ramp: x = (0.6 + 3 tan) / (k + tan).
    for (const int v : {300, 320, 330}) {
      const double k = RowSlope(o, v);
      const double x = (o.mounting.height_m + 3.0 * tan_s) / (k + tan_s);
      ASSERT_GT(x, 3.0) << "v " << v;
      for (const int u : {40, 319, 600}) {
        EXPECT_EQ(LabelAt(f, u, v), kLabelFloor) << "u " << u << " v " << v;
        EXPECT_NEAR(DispAt(f, u, v), Fb(o) / x, kDispPrecision) << "u " << u << " v " << v;
      }
    }
    // Short of the ramp the floor is flat: depth 0.6 / k.
    EXPECT_NEAR(DispAt(f, 319, 400), Fb(o) * RowSlope(o, 400) / 0.6, kDispPrecision);
  }
}

TEST(FloorRayCastTest, KerbFaceIsHitAtItsX) {
  SceneOptions o = testing::DemoCameraScene(0.0);
  o.ground = Ramp(3.0, 0.0, 0.12);
  const Frame f = Scene(o).Render(0.0);
  // Rows whose ray is between 0 and 0.12 m high at x = 3 m: 0.6 - 3 k in
  // [0, 0.12], i.e. v in [317.3, 336.7].
  for (int v = 318; v <= 336; ++v) {
    for (const int u : {10, 319, 630}) {
      ASSERT_EQ(LabelAt(f, u, v), kLabelFloor) << "u " << u << " v " << v;
      ASSERT_NEAR(DispAt(f, u, v), Fb(o) / 3.0, kDispPrecision) << "u " << u << " v " << v;
    }
  }
  // Just above: the top of the kerb, 0.48 m below the camera.
  EXPECT_NEAR(DispAt(f, 319, 317), Fb(o) * RowSlope(o, 317) / 0.48, kDispPrecision);
  // Just below: the floor in front of it.
  EXPECT_NEAR(DispAt(f, 319, 337), Fb(o) * RowSlope(o, 337) / 0.6, kDispPrecision);
}

TEST(FloorRayCastTest, StepDownHidesTheFloorBehindIt) {
  SceneOptions o = testing::DemoCameraScene(0.0);
  o.ground = Ramp(3.0, 0.0, -0.12);
  const Frame f = Scene(o).Render(0.0);
  // The lower floor is seen from 0.72 / (0.6 / 3) = 3.6 m on: no depth in
  // (3, 3.6) m, both sides of the gap seen.
  int hidden = 0, near_side = 0, far_side = 0;
  for (int v = 0; v < f.label.rows; ++v) {
    for (int u = 0; u < f.label.cols; ++u) {
      if (LabelAt(f, u, v) != kLabelFloor) continue;
      const double depth = Fb(o) / DispAt(f, u, v);
      hidden += depth > 3.0 + 1e-4 && depth < 3.6 - 1e-4;
      near_side += depth > 2.9 && depth <= 3.0 + 1e-4;
      far_side += depth >= 3.6 - 1e-4 && depth < 3.75;
    }
  }
  EXPECT_EQ(hidden, 0);
  EXPECT_GT(near_side, 640);
  EXPECT_GT(far_side, 640);
}

TEST(FloorRayCastTest, NothingBeyondTheEndButObstacles) {
  SceneOptions o = testing::DemoCameraScene(0.1);
  o.ground.end_x_m = 6.0;
  o.boxes.push_back(MakeBox(7.0, 1.0, 0.5, 0.5, 1.0));
  const Frame f = Scene(o).Render(0.0);
  int floor = 0, beyond = 0;
  for (int v = 0; v < f.label.rows; v += 2) {
    for (int u = 0; u < f.label.cols; u += 2) {
      if (LabelAt(f, u, v) == kLabelFloor) {
        ++floor;
        beyond += PointAt(o, f, u, v).x() > 6.0 + 1e-3;
      } else if (LabelAt(f, u, v) == kLabelNone) {
        ASSERT_EQ(DispAt(f, u, v), 0.0f);
      }
    }
  }
  EXPECT_GT(floor, 10000);
  EXPECT_EQ(beyond, 0);
  // The ray of row 242 reaches the flat floor at 0.6 / (sin(0.1) + cos(0.1)
  // 2.5 / 486) = 5.7 m; row 240 would at 6.0 m, and rows above it fall into
  // the void.
  EXPECT_EQ(LabelAt(f, 100, 242), kLabelFloor);
  EXPECT_EQ(LabelAt(f, 100, 235), kLabelNone);
  EXPECT_EQ(DispAt(f, 100, 235), 0.0f);
  EXPECT_GT(cv::countNonZero(f.label == kLabelObstacleBase), 200);
}

TEST(FloorRayCastTest, CrossSlopeRaisesTheLeftSide) {
  SceneOptions o = testing::DemoCameraScene(0.1);
  o.ground.cross_slope_rad = 5.0 * kRadPerDeg;
  const Frame f = Scene(o).Render(0.0);
  int checked = 0;
  for (int v = 250; v < f.label.rows; v += 5) {
    for (int u = 0; u < f.label.cols; u += 5) {
      ASSERT_EQ(LabelAt(f, u, v), kLabelFloor) << "u " << u << " v " << v;
      const Eigen::Vector3d p = PointAt(o, f, u, v);
      ASSERT_NEAR(p.z(), p.y() * kTan5, 1e-4 * p.x()) << "u " << u << " v " << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
  // On one row the raised left side (y > 0) is nearer.
  EXPECT_GT(DispAt(f, 40, 300), DispAt(f, 600, 300) + 1.0);
}

TEST(FloorRayCastTest, EveryFloorPixelLiesOnTheSurface) {
  SceneOptions o = testing::DemoCameraScene(0.15, 8.0 * kRadPerDeg);
  o.ground.segments = {FloorSegment{1.5, -4.0 * kRadPerDeg, 0.0},
                       FloorSegment{3.0, 8.0 * kRadPerDeg, 0.1}};
  o.ground.cross_slope_rad = -3.0 * kRadPerDeg;
  o.ground.end_x_m = 9.0;
  const Frame f = Scene(o).Render(0.0);
  int on_planes = 0, on_face = 0;
  for (int v = 0; v < f.label.rows; v += 3) {
    for (int u = 0; u < f.label.cols; u += 3) {
      if (LabelAt(f, u, v) != kLabelFloor) continue;
      const Eigen::Vector3d p = PointAt(o, f, u, v);
      const double tolerance = 1e-4 * p.norm();
      if (std::abs(p.x() - 3.0) < tolerance) {
        // The face of the step at 3 m, between the heights either side.
        const double below = FloorHeightAt(o.ground, 2.999999, p.y());
        EXPECT_GE(p.z(), below - tolerance);
        EXPECT_LE(p.z(), below + 0.1 + tolerance);
        ++on_face;
      } else {
        ASSERT_NEAR(p.z(), FloorHeightAt(o.ground, p.x(), p.y()), tolerance)
            << "u " << u << " v " << v;
        ++on_planes;
      }
    }
  }
  EXPECT_GT(on_planes, 5000);
  EXPECT_GT(on_face, 50);
}

TEST(FloorRayCastTest, ShapedFloorThatIsFlatMatchesTheFlatFloor) {
  // An end beyond the range sends the floor through the shaped ray cast.
  SceneOptions flat = testing::DemoCameraScene(0.1, 0.05);
  flat.boxes.push_back(MakeBox(2.5, 0.3, 0.4, 0.4, 0.8));
  SceneOptions shaped = flat;
  shaped.ground.end_x_m = 1000.0;
  shaped.ground.segments = {FloorSegment{2.0, 0.0, 0.0}};
  const Frame a = Scene(flat).Render(0.0);
  const Frame b = Scene(shaped).Render(0.0);
  EXPECT_EQ(cv::countNonZero(a.label != b.label), 0);
  EXPECT_LT(cv::norm(a.disparity, b.disparity, cv::NORM_INF), kDispPrecision);
}

// --- Obstacles on a shaped floor ------------------------------------------------------

TEST(FloorObstacleTest, ObstaclesOnARampStandOnIt) {
  SceneOptions o = testing::DemoCameraScene(0.1);
  o.ground = Ramp(3.0, 5.0 * kRadPerDeg);
  o.boxes.push_back(MakeBox(4.0, 0.0, 0.4, 0.4, 0.5));
  o.cylinders.push_back(testing::MakeCylinder(5.0, -0.8, 0.25, 0.6));
  const Frame f = Scene(o).Render(0.0);
  ASSERT_EQ(f.obstacles.size(), 2u);
  EXPECT_NEAR(f.obstacles[0].base_z_m, kTan5, kPrecision);
  EXPECT_NEAR(f.obstacles[1].base_z_m, 2.0 * kTan5, kPrecision);
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    const auto id = static_cast<std::uint16_t>(kLabelObstacleBase + i);
    // The lowest pixel of the obstacle in the column of its centre.
    const Eigen::Vector2d c = f.obstacles[i].center_m;
    const Eigen::Vector3d seen =
        OpticalToBaseRotation(o.mounting).transpose() *
        (Eigen::Vector3d(c.x(), c.y(), 0.0) - LeftCameraCentre(o.mounting));
    const int u =
        static_cast<int>(std::lround(o.camera.cx_px + o.camera.focal_px * seen.x() / seen.z()));
    int lowest = -1;
    for (int v = 0; v < f.label.rows; ++v) {
      if (LabelAt(f, u, v) == id) lowest = v;
    }
    ASSERT_GE(lowest, 0);
    const Eigen::Vector3d bottom = PointAt(o, f, u, lowest);
    // Within one pixel's height (< 1 cm at these depths) of the base.
    EXPECT_NEAR(bottom.z(), f.obstacles[i].base_z_m, 0.01);
    // Its top: the highest pixel lies at base + height.
    int highest = f.label.rows;
    for (int v = f.label.rows - 1; v >= 0; --v) {
      if (LabelAt(f, u, v) == id) highest = v;
    }
    EXPECT_NEAR(PointAt(o, f, u, highest).z(), f.obstacles[i].base_z_m + f.obstacles[i].height_m,
                0.015);
  }
}

// --- Validation -----------------------------------------------------------------------

// Checks that 'change' applied to the demo camera scene is accepted, or
// refused with a message naming 'field'.
void ExpectValid(const std::function<void(SceneOptions&)>& change, bool valid,
                 const std::string& field) {
  SceneOptions o = testing::DemoCameraScene(0.1);
  change(o);
  if (valid) {
    EXPECT_NO_THROW(ValidateSceneOptions(o)) << field;
    return;
  }
  try {
    ValidateSceneOptions(o);
    ADD_FAILURE() << "accepted " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(FloorValidateTest, GroundBounds) {
  const auto slope = [](double deg) {
    return [deg](SceneOptions& o) { o.ground = Ramp(3.0, deg * kRadPerDeg); };
  };
  ExpectValid(slope(79.9), true, "slope");
  ExpectValid(slope(-79.9), true, "slope");
  ExpectValid(slope(80.0), false, "ground.segments[0].slope_rad");
  ExpectValid(slope(-80.0), false, "ground.segments[0].slope_rad");
  const auto cross = [](double deg) {
    return [deg](SceneOptions& o) { o.ground.cross_slope_rad = deg * kRadPerDeg; };
  };
  ExpectValid(cross(44.9), true, "cross");
  ExpectValid(cross(-45.0), false, "ground.cross_slope_rad");
  const auto second_at = [](double x) {
    return [x](SceneOptions& o) {
      o.ground.segments = {FloorSegment{3.0, 0.0, 0.1}, FloorSegment{x, 0.0, 0.1}};
    };
  };
  ExpectValid(second_at(3.001), true, "sorted");
  ExpectValid(second_at(3.0), false, "ground.segments[1].start_x_m");
  ExpectValid(second_at(2.0), false, "ground.segments[1].start_x_m");
  const auto end = [](double x) { return [x](SceneOptions& o) { o.ground.end_x_m = x; }; };
  ExpectValid(end(0.001), true, "end");
  ExpectValid(end(std::numeric_limits<double>::infinity()), true, "end");
  ExpectValid(end(0.0), false, "ground.end_x_m");
  ExpectValid(end(std::numeric_limits<double>::quiet_NaN()), false, "ground.end_x_m");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectValid([&](SceneOptions& o) { o.ground = Ramp(nan, 0.0); }, false,
              "ground.segments[0].start_x_m");
  ExpectValid([&](SceneOptions& o) { o.ground = Ramp(3.0, 0.0, nan); }, false,
              "ground.segments[0].step_m");
  ExpectValid([&](SceneOptions& o) { o.ground.cross_slope_rad = nan; }, false,
              "ground.cross_slope_rad");
  // The camera must stay above a floor that rises under it.
  ExpectValid([](SceneOptions& o) { o.ground = Ramp(-1.0, 0.0, 0.59); }, true, "camera");
  ExpectValid([](SceneOptions& o) { o.ground = Ramp(-1.0, 0.0, 0.61); }, false,
              "the left camera must be above the floor");
}

// --- Ground truth of the floor's shape --------------------------------------------------

TEST(GroundSteepnessTest, StepsAndSteepSegmentsWithinTheWindow) {
  const double limit = 15.0 * kRadPerDeg;
  const GroundOptions kerb = Ramp(3.0, 0.0, 0.12);
  EXPECT_TRUE(testing::IsGroundSteeperThan(kerb, 2.51, 0.0, limit, 0.5));
  EXPECT_FALSE(testing::IsGroundSteeperThan(kerb, 2.49, 0.0, limit, 0.5));
  EXPECT_TRUE(testing::IsGroundSteeperThan(kerb, 3.49, 0.0, limit, 0.5));
  EXPECT_FALSE(testing::IsGroundSteeperThan(kerb, 3.51, 0.0, limit, 0.5));
  EXPECT_TRUE(testing::IsGroundSteeperThan(Ramp(3.0, 0.0, -0.05), 3.0, 2.0, limit, 0.1));
  // A segment counts by its slope, either sign, strictly above the limit.
  for (const double sign : {1.0, -1.0}) {
    const GroundOptions steep = Ramp(3.0, sign * 15.1 * kRadPerDeg);
    const GroundOptions gentle = Ramp(3.0, sign * 14.9 * kRadPerDeg);
    EXPECT_TRUE(testing::IsGroundSteeperThan(steep, 5.0, 0.0, limit, 0.2));
    EXPECT_FALSE(testing::IsGroundSteeperThan(gentle, 5.0, 0.0, limit, 0.2));
    EXPECT_TRUE(testing::IsGroundSteeperThan(steep, 2.81, 0.0, limit, 0.2));
    EXPECT_FALSE(testing::IsGroundSteeperThan(steep, 2.79, 0.0, limit, 0.2));
  }
  // A steep segment that ends before the window does not count.
  GroundOptions bump = Ramp(3.0, 20.0 * kRadPerDeg);
  bump.segments.push_back(FloorSegment{3.5, 0.0, 0.0});
  EXPECT_TRUE(testing::IsGroundSteeperThan(bump, 3.69, 0.0, limit, 0.2));
  EXPECT_FALSE(testing::IsGroundSteeperThan(bump, 3.71, 0.0, limit, 0.2));
  // The drop-off at the floor's end is a step; nothing lies beyond it.
  GroundOptions drop;
  drop.end_x_m = 6.0;
  EXPECT_TRUE(testing::IsGroundSteeperThan(drop, 5.81, 0.0, limit, 0.2));
  EXPECT_FALSE(testing::IsGroundSteeperThan(drop, 5.79, 0.0, limit, 0.2));
  EXPECT_FALSE(testing::IsGroundSteeperThan(drop, 6.3, 0.0, limit, 0.2));
  // The cross slope is not counted; the flat floor has nothing.
  GroundOptions across;
  across.cross_slope_rad = 30.0 * kRadPerDeg;
  EXPECT_FALSE(testing::IsGroundSteeperThan(across, 3.0, 1.0, limit, 1.0));
  EXPECT_FALSE(testing::IsGroundSteeperThan(GroundOptions{}, 3.0, 0.0, limit, 100.0));
}

}  // namespace
}  // namespace xhmap::scene
