#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/config/dictionary.h"
#include "services/common/grid/cell_values.h"
#include "services/obstacle/evaluation/evaluation_options.h"
#include "services/obstacle/evaluation/grid_score.h"
#include "services/obstacle/evaluation/overlay_picture.h"
#include "services/obstacle/evaluation/road_plane.h"

namespace xhmap::evaluation {
namespace {

constexpr double kPrecision = 1e-9;
constexpr double kCameraHeightM = 1.65;
const geometry::StereoIntrinsics kCamera{700.0, 0.5, 600.0, 180.0};

// A point of the reference at base_link (x, y) [m] (pitch 0) and 'height_m'
// above the road plane y = kCameraHeightM of the optical frame.
ScenePoint PointAt(double x_m, double y_m, double height_m) {
  ScenePoint p;
  p.position_m = Eigen::Vector3d(-y_m, kCameraHeightM - height_m, x_m);
  p.u_px = kCamera.cx_px + kCamera.focal_px * p.position_m.x() / x_m;
  p.disparity_px = kCamera.focal_px * kCamera.baseline_m / x_m;
  return p;
}

Plane LevelRoad() {
  Plane road;
  road.normal = Eigen::Vector3d(0.0, -1.0, 0.0);
  road.offset_m = kCameraHeightM;
  return road;
}

xh::GroundProjection Projection() {
  xh::GroundProjection p;
  p.geometry = kCamera;
  p.camera_height_m = kCameraHeightM;
  return p;
}

// 1 m cells: 20 along x from 0, 4 along y from -2 m.
grid::GridLayout Layout() {
  grid::GridLayout l;
  l.resolution_m = 1.0;
  l.width = 20;
  l.height = 4;
  l.origin_x_m = 0.0;
  l.origin_y_m = -2.0;
  return l;
}

grid::OccupancyGrid FreeGrid() {
  grid::OccupancyGrid g;
  static_cast<grid::GridLayout&>(g) = Layout();
  g.data.assign(static_cast<std::size_t>(g.width * g.height), grid::kOccupancyFree);
  return g;
}

ReferenceCells EmptyReference() {
  return MakeReferenceCells({}, LevelRoad(), Projection(), Layout(), ReferenceOptions{});
}

TEST(PointsFromDisparityTest, ThalesForEveryValidPixel) {
  cv::Mat d(3, 4, CV_32FC1, cv::Scalar(0.0f));
  d.at<float>(2, 3) = 35.0f;
  d.at<float>(0, 1) = std::numeric_limits<float>::quiet_NaN();
  d.at<float>(1, 1) = -2.0f;
  const std::vector<ScenePoint> points = PointsFromDisparity(d, kCamera);
  ASSERT_EQ(points.size(), 1u);
  const double z = 700.0 * 0.5 / 35.0;
  EXPECT_NEAR(points[0].position_m.z(), z, kPrecision);
  EXPECT_NEAR(points[0].position_m.x(), (3 - 600.0) * z / 700.0, kPrecision);
  EXPECT_NEAR(points[0].position_m.y(), (2 - 180.0) * z / 700.0, kPrecision);
  EXPECT_EQ(points[0].u_px, 3.0);
  EXPECT_EQ(points[0].disparity_px, 35.0);
}

TEST(FitRoadPlaneTest, FindsTheTiltedRoadAmongObstaclePoints) {
  // Road pitched 0.05 rad (nose down): its normal leans towards +z.
  const double pitch = 0.05;
  const Eigen::Vector3d up(0.0, -std::cos(pitch), std::sin(pitch));
  std::vector<ScenePoint> points;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 10; ++j) {
      ScenePoint p;
      const double x = -3.0 + 0.6 * j, z = 3.0 + 0.5 * i;
      // On the plane up . p + h = 0: solve for y.
      p.position_m = Eigen::Vector3d(x, (up.z() * z + kCameraHeightM) / std::cos(pitch), z);
      points.push_back(p);
    }
  }
  // A wall of 300 points 8 m ahead: fewer than the road's 400.
  for (int i = 0; i < 300; ++i) {
    ScenePoint p;
    p.position_m = Eigen::Vector3d(-1.5 + 0.01 * i, -0.5 + 0.004 * i, 8.0);
    points.push_back(p);
  }
  const auto fit = FitRoadPlane(points, PlaneFitOptions{});
  ASSERT_TRUE(fit);
  EXPECT_EQ(fit->inliers, 400);
  EXPECT_EQ(fit->candidates, 700);
  EXPECT_NEAR(fit->plane.normal.dot(up), 1.0, 1e-9);
  EXPECT_NEAR(fit->plane.offset_m, kCameraHeightM, 1e-9);
}

TEST(FitRoadPlaneTest, NothingBeyondTheDepthOrWithoutAPlane) {
  std::vector<ScenePoint> points(3);
  for (int i = 0; i < 3; ++i) points[i].position_m = Eigen::Vector3d(i, 1.0, 40.0 + i);
  EXPECT_FALSE(FitRoadPlane(points, PlaneFitOptions{}));  // beyond 30 m
  PlaneFitOptions far;
  far.max_depth_m = 100.0;
  EXPECT_FALSE(FitRoadPlane(points, far));  // collinear
  far.iterations = 0;
  EXPECT_THROW(FitRoadPlane(points, far), std::invalid_argument);
}

TEST(ReferenceCellsTest, MinPointsJustReachedAndJustMissed) {
  // Three points in cell (5, 2), two in cell (15, 1).
  const std::vector<ScenePoint> points = {PointAt(5.2, 0.3, 1.0), PointAt(5.5, 0.5, 0.5),
                                          PointAt(5.8, 0.9, 1.9), PointAt(15.5, -0.5, 1.0),
                                          PointAt(15.4, -0.2, 1.0)};
  ReferenceOptions o;
  o.min_points = 3;
  ReferenceCells r = MakeReferenceCells(points, LevelRoad(), Projection(), Layout(), o);
  const grid::GridLayout l = Layout();
  EXPECT_EQ(r.points[l.Index(5, 2)], 3);
  EXPECT_EQ(r.points[l.Index(15, 1)], 2);
  EXPECT_TRUE(r.obstacle[l.Index(5, 2)]);
  EXPECT_FALSE(r.obstacle[l.Index(15, 1)]);
  o.min_points = 4;
  r = MakeReferenceCells(points, LevelRoad(), Projection(), Layout(), o);
  EXPECT_FALSE(r.obstacle[l.Index(5, 2)]);
  o.min_points = 2;
  r = MakeReferenceCells(points, LevelRoad(), Projection(), Layout(), o);
  EXPECT_TRUE(r.obstacle[l.Index(15, 1)]);
  o.min_points = 0;
  EXPECT_THROW(MakeReferenceCells(points, LevelRoad(), Projection(), Layout(), o),
               std::invalid_argument);
}

TEST(ReferenceCellsTest, HeightLimitsJustInsideAndOutside) {
  ReferenceOptions o;
  o.min_points = 1;
  o.min_height_m = 0.3;
  o.max_height_m = 2.0;
  const grid::GridLayout l = Layout();
  const auto count = [&](double h) {
    return MakeReferenceCells({PointAt(3.5, 0.5, h)}, LevelRoad(), Projection(), l, o)
        .points[l.Index(3, 2)];
  };
  EXPECT_EQ(count(0.29), 0);
  EXPECT_EQ(count(0.31), 1);
  EXPECT_EQ(count(1.99), 1);
  EXPECT_EQ(count(2.01), 0);
}

TEST(ScoreGridTest, PrecisionAndRecallPerRangeBin) {
  grid::OccupancyGrid g = FreeGrid();
  ReferenceCells r = EmptyReference();
  const grid::GridLayout l = Layout();
  // Near bin: occupied (2,1) (3,1) (4,1) (5,0); reference (2,1) (3,1) (7,3).
  for (const auto& c : {std::pair{2, 1}, {3, 1}, {4, 1}, {5, 0}}) {
    g.data[l.Index(c.first, c.second)] = grid::kOccupancyObstacle;
  }
  for (const auto& c : {std::pair{2, 1}, {3, 1}, {7, 3}})
    r.obstacle[l.Index(c.first, c.second)] = 1;
  // Far bin: one occupied at 65 (shown occupied), one at 49 (not), one
  // reference cell under the first.
  g.data[l.Index(12, 2)] = grid::kOccupancyObstacleMin;
  g.data[l.Index(14, 2)] = grid::kOccupancyShownOccupiedMin - 1;
  r.obstacle[l.Index(12, 2)] = 1;
  // Beyond the last edge: ignored.
  g.data[l.Index(19, 0)] = grid::kOccupancyObstacle;

  const std::vector<RangeScore> s = ScoreGrid(g, r, {0.0, 10.0, 19.0}, 0);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].occupied, 4);
  EXPECT_EQ(s[0].supported, 2);
  EXPECT_EQ(s[0].reference, 3);
  EXPECT_EQ(s[0].recalled, 2);
  EXPECT_DOUBLE_EQ(s[0].Precision(), 0.5);
  EXPECT_DOUBLE_EQ(s[0].Recall(), 2.0 / 3.0);
  EXPECT_EQ(s[1].occupied, 1);
  EXPECT_EQ(s[1].supported, 1);
  EXPECT_EQ(s[1].reference, 1);
  EXPECT_EQ(s[1].recalled, 1);
  const RangeScore t = Total(s);
  EXPECT_EQ(t.occupied, 5);
  EXPECT_EQ(t.supported, 3);
  EXPECT_DOUBLE_EQ(t.Recall(), 0.75);
  EXPECT_DOUBLE_EQ(t.min_x_m, 0.0);
  EXPECT_DOUBLE_EQ(t.max_x_m, 19.0);

  // One cell of tolerance: (4,1) touches (3,1); (5,0) and (7,3) stay alone.
  const std::vector<RangeScore> near = ScoreGrid(g, r, {0.0, 10.0, 19.0}, 1);
  EXPECT_EQ(near[0].supported, 3);
  EXPECT_EQ(near[0].recalled, 2);
}

TEST(ScoreGridTest, EmptyBinsScoreOne) {
  const std::vector<RangeScore> s = ScoreGrid(FreeGrid(), EmptyReference(), {0.0, 20.0}, 0);
  EXPECT_DOUBLE_EQ(s[0].Precision(), 1.0);
  EXPECT_DOUBLE_EQ(s[0].Recall(), 1.0);
}

TEST(ScoreGridTest, RefusesOtherLayoutsAndBadEdges) {
  grid::OccupancyGrid g = FreeGrid();
  EXPECT_THROW(ScoreGrid(g, EmptyReference(), {0.0}, 0), std::invalid_argument);
  EXPECT_THROW(ScoreGrid(g, EmptyReference(), {0.0, 10.0, 10.0}, 0), std::invalid_argument);
  EXPECT_THROW(ScoreGrid(g, EmptyReference(), {0.0, 10.0}, -1), std::invalid_argument);
  g.resolution_m = 0.5;
  EXPECT_THROW(ScoreGrid(g, EmptyReference(), {0.0, 10.0}, 0), std::invalid_argument);
}

TEST(RenderOverlayTest, ColoursByAgreement) {
  grid::OccupancyGrid g = FreeGrid();
  ReferenceCells r = EmptyReference();
  const grid::GridLayout l = Layout();
  g.data[l.Index(2, 1)] = grid::kOccupancyObstacle;  // both
  r.obstacle[l.Index(2, 1)] = 1;
  g.data[l.Index(3, 1)] = grid::kOccupancyObstacle;  // grid only
  r.obstacle[l.Index(4, 1)] = 1;                     // reference only
  g.data[l.Index(5, 0)] = grid::kOccupancyUnknown;
  const cv::Mat p = RenderOverlay(g, r, {}, 2);
  ASSERT_EQ(p.size(), cv::Size(8, 40));
  // Cell (col, row) is drawn at picture (x = 2 (height-1-row), y = 2 (width-1-col)).
  const auto at = [&](int col, int row) {
    return p.at<cv::Vec3b>(2 * (l.width - 1 - col), 2 * (l.height - 1 - row));
  };
  EXPECT_EQ(at(2, 1), kBothColour);
  EXPECT_EQ(at(3, 1), kGridOnlyColour);
  EXPECT_EQ(at(4, 1), kReferenceOnlyColour);
  EXPECT_EQ(at(5, 0), kUnknownColour);
  EXPECT_EQ(at(6, 0), kFreeColour);
}

constexpr char kOptions[] =
    "camera: {focal_px: 707.0912, baseline_m: 0.537, cx_px: 601.8873, cy_px: 183.1104, "
    "pitch_rad: 0.0}\n"
    "reference: {min_points: 3, tolerance_cells: 1, range_edges_m: [0, 10, 20]}\n"
    "floor: {from_frame: true, min_disparity_px: 16, max_disparity_px: 100, "
    "spread_quantile: 0.9}\n"
    "plane: {inlier_distance_m: 0.1, max_depth_m: 30, iterations: 300, seed: 7}\n";

TEST(EvaluationOptionsTest, ReadsEveryKey) {
  const auto d = config::Dictionary::LoadString(kOptions);
  const EvaluationOptions o = CreateEvaluationOptions(d);
  d.CheckAllKeysUsed();
  EXPECT_DOUBLE_EQ(o.camera.focal_px, 707.0912);
  EXPECT_DOUBLE_EQ(o.camera.baseline_m, 0.537);
  EXPECT_EQ(o.min_points, 3);
  EXPECT_EQ(o.tolerance_cells, 1);
  EXPECT_EQ(o.range_edges_m, (std::vector<double>{0.0, 10.0, 20.0}));
  EXPECT_EQ(o.plane.iterations, 300);
  EXPECT_EQ(o.plane.seed, 7u);
  EXPECT_TRUE(o.floor_from_frame);
  EXPECT_DOUBLE_EQ(o.floor.min_disparity_px, 16.0);
  EXPECT_DOUBLE_EQ(o.floor.max_disparity_px, 100.0);
  EXPECT_DOUBLE_EQ(o.floor.spread_quantile, 0.9);
  EXPECT_DOUBLE_EQ(o.floor.level_width_px, xh::CalibrationOptions{}.level_width_px);
}

TEST(EvaluationOptionsTest, RefusesUnknownKeysAndBadValues) {
  const auto error = [](const std::string& yaml) {
    try {
      const auto d = config::Dictionary::LoadString(yaml);
      CreateEvaluationOptions(d);
      d.CheckAllKeysUsed();
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(std::string(kOptions) + "extra: 1\n").find("extra"), std::string::npos);
  std::string edges(kOptions);
  edges.replace(edges.find("[0, 10, 20]"), 11, "[0, 20, 10]");
  EXPECT_NE(error(edges).find("reference.range_edges_m"), std::string::npos);
  std::string points(kOptions);
  points.replace(points.find("min_points: 3"), 13, "min_points: 0");
  EXPECT_NE(error(points).find("reference.min_points"), std::string::npos);
}

}  // namespace
}  // namespace xhmap::evaluation
