// The XH-map pipeline on synthetic scenes: a floor with boxes and cylinders
// rendered by the scene library with exact disparity, labels and ground
// truth, seen with roll up to 15 degrees, pitch 5 degrees off the
// calibration and noisy disparities.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "services/camera/scene/scene.h"
#include "services/camera/scene/scene_testing.h"
#include "services/common/geometry/angles.h"
#include "services/obstacle/xh/demo_camera_testing.h"
#include "services/obstacle/xh/pipeline.h"
#include "services/obstacle/xh/stage_pictures.h"
#include "tests/scene/empty_floor_calibration.h"

namespace xhmap::xh {
namespace {

constexpr double kHeightM = 0.6;
constexpr double kCalibrationPitch = 0.1;
constexpr double kDegree = geometry::kRadPerDeg;
constexpr double kGridCellM = 0.1;

// The demo camera at the given tilt with noisy disparities.
scene::SceneOptions BaseScene(double roll, double pitch, double sigma, double dropout) {
  scene::SceneOptions o = scene::testing::DemoCameraScene(pitch, roll);
  o.noise.disparity_sigma_px = sigma;
  o.noise.dropout_fraction = dropout;
  o.noise.seed = 7;
  return o;
}

using scene::testing::MakeBox;
using scene::testing::MakeCylinder;

struct SceneCase {
  std::string name;
  double roll;
  double pitch;
  std::vector<scene::Box> boxes;
  std::vector<scene::Cylinder> cylinders;
};

std::vector<SceneCase> Cases() {
  return {
      {"level",
       0.0,
       kCalibrationPitch,
       {MakeBox(2.0, 0.5, 0.4, 0.4, 0.6), MakeBox(3.5, -1.0, 0.5, 0.6, 0.8)},
       {MakeCylinder(5.0, 0.8, 0.2, 0.9)}},
      {"roll+15 pitch+5",
       15 * kDegree,
       kCalibrationPitch + 5 * kDegree,
       {MakeBox(2.5, -0.6, 0.5, 0.5, 0.7), MakeBox(4.5, 1.0, 0.6, 0.6, 1.0)},
       {}},
      {"roll-15 pitch-5",
       -15 * kDegree,
       kCalibrationPitch - 5 * kDegree,
       {MakeBox(5.5, -1.2, 0.6, 0.6, 1.0)},
       {MakeCylinder(1.8, 0.0, 0.2, 0.5)}},
      {"roll+6 pitch-3, yawed box",
       6 * kDegree,
       kCalibrationPitch - 3 * kDegree,
       {MakeBox(3.0, 0.3, 0.5, 0.3, 0.6, 0.5)},
       {MakeCylinder(4.0, -1.2, 0.25, 0.8)}},
      {"roll-9 pitch+3, three",
       -9 * kDegree,
       kCalibrationPitch + 3 * kDegree,
       {MakeBox(2.2, 0.9, 0.4, 0.4, 0.5), MakeBox(5.8, 0.2, 0.6, 0.8, 1.2)},
       {MakeCylinder(3.2, -0.6, 0.15, 1.0)}},
      {"roll+12, low box and pole",
       12 * kDegree,
       kCalibrationPitch,
       {MakeBox(2.5, 0.2, 0.25, 0.25, 0.3)},
       {MakeCylinder(3.6, -0.8, 0.05, 1.5)}},
  };
}

// Frames of the empty floor at the calibration tilt, calibrated like
// xhmap-calibrate does.
FloorCalibration Calibrate(double sigma) {
  return testing::CalibrateEmptyFloor(BaseScene(0.0, kCalibrationPitch, sigma, 0.05),
                                      DemoGeometry(), geometry::RollPitch{0.0, kCalibrationPitch});
}

PipelineOptions Options(const FloorCalibration& calibration) {
  PipelineOptions o;
  o.camera_height_m = kHeightM;
  o.calibration = calibration;
  o.grid.resolution_m = kGridCellM;
  return o;
}

std::string PictureDir() {
  const char* dir = std::getenv("XHMAP_PICTURES_DIR");
  return dir ? std::string(dir) : "";
}

using scene::testing::DistanceToFootprint;

class CalibrationFromSceneTest : public ::testing::Test {};

TEST_F(CalibrationFromSceneTest, RecoversTheExactFloorLine) {
  const FloorCalibration cal = Calibrate(0.25);
  const geometry::StereoIntrinsics g = DemoGeometry();
  // v_floor(d) = cy - f tan(theta) + d h / (B cos(theta)); the ray through
  // a pixel's centre hits the floor, so the line holds at pixel centres.
  const double increment = kHeightM / (g.baseline_m * std::cos(kCalibrationPitch));
  const double base = g.cy_px - g.focal_px * std::tan(kCalibrationPitch) + 9.0 * increment;
  EXPECT_NEAR(cal.band.increment_rows_per_px, increment, 0.005 * increment);
  EXPECT_NEAR(cal.band.base_row_px, base, 0.5);
  EXPECT_NEAR(FloorRow(cal.band, 40.0), base + 31.0 * increment, 0.5);
  EXPECT_GT(cal.inlier_fraction, 0.95);
  EXPECT_GT(cal.band.spread_rows, 2.0);
  EXPECT_LT(cal.band.spread_rows, 8.0);
}

class SceneTest : public ::testing::TestWithParam<SceneCase> {
 protected:
  static void SetUpTestSuite() { calibration_ = new FloorCalibration(Calibrate(0.25)); }
  static void TearDownTestSuite() {
    delete calibration_;
    calibration_ = nullptr;
  }
  static FloorCalibration* calibration_;
};

FloorCalibration* SceneTest::calibration_ = nullptr;

TEST_P(SceneTest, ObstaclesFoundFloorRemovedNoFalseCells) {
  const SceneCase& c = GetParam();
  scene::SceneOptions so = BaseScene(c.roll, c.pitch, 0.25, 0.05);
  so.boxes = c.boxes;
  so.cylinders = c.cylinders;
  const scene::Frame frame = scene::Scene(so).Render(0.0);
  const geometry::RollPitch tilt{c.roll, c.pitch};
  PipelineOptions options = Options(*calibration_);
  Pipeline pipeline(options);
  const PipelineResult& r = pipeline.Process(frame.disparity, DemoGeometry(), tilt);

  // Every obstacle in range (1.5 .. 6 m ahead) is detected within one grid
  // cell of its footprint, and its grid cell is occupied.
  int in_range = 0;
  double worst_m = 0.0;  // largest distance of a detection to its obstacle's footprint
  for (const scene::GroundTruthObstacle& o : frame.obstacles) {
    const double distance = o.center_m.norm();
    if (distance < 1.5 || distance > 6.0) continue;
    ++in_range;
    double best = 1e9;
    const Detection* found = nullptr;
    for (const Detection& d : r.detections) {
      const double e = DistanceToFootprint(o, d.x_m, d.y_m);
      if (e < best) {
        best = e;
        found = &d;
      }
    }
    ASSERT_NE(found, nullptr) << c.name << ": obstacle " << o.index << " not detected";
    worst_m = std::max(worst_m, best);
    EXPECT_LE(best, kGridCellM) << c.name << ": obstacle " << o.index << " at (" << o.center_m.x()
                                << ", " << o.center_m.y() << "), detection (" << found->x_m << ", "
                                << found->y_m << ")";
    int col = 0, row = 0;
    ASSERT_TRUE(r.grid.CellOf(found->x_m, found->y_m, col, row));
    int occupied = 0;  // the detection's cell or a neighbour
    for (int dc = -1; dc <= 1; ++dc) {
      for (int dr = -1; dr <= 1; ++dr) {
        if (col + dc >= 0 && col + dc < r.grid.width && row + dr >= 0 && row + dr < r.grid.height) {
          occupied = std::max<int>(occupied, r.grid.At(col + dc, row + dr));
        }
      }
    }
    EXPECT_GE(occupied, grid::kOccupancyObstacleMin) << c.name << ": obstacle " << o.index;
  }
  EXPECT_EQ(in_range, static_cast<int>(frame.obstacles.size())) << c.name;
  // No detection without an obstacle under it.
  for (const Detection& d : r.detections) {
    double best = 1e9;
    for (const auto& o : frame.obstacles)
      best = std::min(best, DistanceToFootprint(o, d.x_m, d.y_m));
    EXPECT_LE(best, kGridCellM) << c.name << ": detection at (" << d.x_m << ", " << d.y_m << ")";
  }

  // The floor alone (obstacle pixels cleared through the label image): at
  // least 99% of its pixels in the XH-map's range are removed, by the floor
  // band alone (metric band off), and no XH-map cell reaches the obstacle
  // threshold.
  cv::Mat floor_only = frame.disparity.clone();
  floor_only.setTo(0.0f, frame.label != scene::kLabelFloor);
  options.height_band.metric_enabled = false;
  Pipeline floor_pipeline(options);
  const PipelineResult& f = floor_pipeline.Process(floor_only, DemoGeometry(), tilt);
  const XhMapLayout& l = f.xh_map.layout;
  // Floor pixels in range in the used part of the compensated frame: all of
  // them are either removed as floor or counted.
  const double in_range_floor =
      static_cast<double>(f.stats.pixels.valid_pixels - f.stats.pixels.out_of_range_pixels);
  ASSERT_GT(in_range_floor, 50000.0) << c.name;
  EXPECT_LE(f.stats.pixels.accepted_pixels, 0.01 * in_range_floor)
      << c.name << ": " << f.stats.pixels.accepted_pixels << " floor pixels left";
  std::uint32_t max_cell = 0;
  for (const auto count : f.xh_map.counts) max_cell = std::max(max_cell, count);
  EXPECT_LT(max_cell, static_cast<std::uint32_t>(options.evidence.occupied_min_count)) << c.name;
  EXPECT_TRUE(f.detections.empty()) << c.name;
  for (const auto v : f.grid.data) ASSERT_LT(v, grid::kOccupancyObstacleMin) << c.name;
  (void)l;
  // The measured figures, for the record.
  std::printf(
      "scene '%s': %d obstacles detected, worst %.3f m from the footprint; "
      "floor pixels left %.3f%%, largest floor cell %u\n",
      c.name.c_str(), in_range, worst_m,
      100.0 * static_cast<double>(f.stats.pixels.accepted_pixels) / in_range_floor, max_cell);

  const std::string dir = PictureDir();
  if (!dir.empty()) {
    const std::string name =
        ::testing::UnitTest::GetInstance()->current_test_info()->value_param()
            ? std::string(::testing::UnitTest::GetInstance()->current_test_info()->name())
                  .substr(std::string("ObstaclesFoundFloorRemovedNoFalseCells/").size())
            : c.name;
    pictures::WritePng(dir + "/scene_" + name + "_grid.png",
                       pictures::RenderOccupancyGrid(r.grid, DetectionMarks(r.detections)));
    pictures::WritePng(dir + "/scene_" + name + "_xhmap.png", pictures::RenderXhMap(r.xh_map));
    ReferenceXhStage stage;
    const XhStageParams params = pipeline.StageParams(frame.disparity.size(), DemoGeometry(), tilt);
    XhMap map;
    XhStageStats stats;
    stage.Run(frame.disparity, params, map, stats);
    pictures::WritePng(dir + "/scene_" + name + "_overlay.png",
                       RenderFloorOverlay(stage, params, 45.0));
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<SceneCase>& info) {
                           std::string name;
                           for (const char ch : info.param.name) {
                             if (std::isalnum(static_cast<unsigned char>(ch))) name += ch;
                             if (ch == '+') name += "p";
                             if (ch == '-') name += "m";
                           }
                           return name;
                         });

// A frame rendered with mounting roll r, compensated with measured roll r
// and calibrated roll 0, matches the frame rendered with roll 0.
TEST(RollSignTest, CompensatedFrameMatchesTheLevelFrame) {
  for (const double roll : {8 * kDegree, -15 * kDegree}) {
    scene::SceneOptions rolled = BaseScene(roll, kCalibrationPitch, 0.0, 0.0);
    rolled.boxes = {MakeBox(2.5, 0.3, 0.5, 0.5, 0.8)};
    scene::SceneOptions level = rolled;
    level.mounting.roll_rad = 0.0;
    const scene::Frame a = scene::Scene(rolled).Render(0.0);
    const scene::Frame b = scene::Scene(level).Render(0.0);
    auto agreement = [&](double measured) {
      cv::Mat compensated;
      CompensateRoll(a.disparity, RollCompensation(measured, 0.0, 319.5, 239.5), compensated);
      int both = 0, close = 0;
      for (int v = 0; v < 480; ++v) {
        for (int u = 0; u < 640; ++u) {
          const float x = compensated.at<float>(v, u);
          const float y = b.disparity.at<float>(v, u);
          if (!(x > 0.0f && y > 0.0f)) continue;
          ++both;
          close += std::abs(x - y) <= 0.25f;
        }
      }
      EXPECT_GT(both, 100000);
      return static_cast<double>(close) / std::max(1, both);
    };
    EXPECT_GT(agreement(roll), 0.98) << "roll " << roll;
    EXPECT_LT(agreement(-roll), 0.5) << "the opposite sign must not match, roll " << roll;
  }
}

// The fused pass on the rolled frame gives the XH-map of the level frame.
TEST(RollSignTest, FusedCompensationMatchesTheLevelXhMap) {
  const double roll = 10 * kDegree;
  scene::SceneOptions rolled = BaseScene(roll, kCalibrationPitch, 0.0, 0.0);
  rolled.boxes = {MakeBox(2.5, 0.3, 0.5, 0.5, 0.8), MakeBox(4.0, -1.0, 0.5, 0.5, 0.8)};
  scene::SceneOptions level = rolled;
  level.mounting.roll_rad = 0.0;
  PipelineOptions o = Options(Calibrate(0.0));
  Pipeline pa(o), pb(o);
  const PipelineResult a = pa.Process(scene::Scene(rolled).Render(0.0).disparity, DemoGeometry(),
                                      geometry::RollPitch{roll, kCalibrationPitch});
  const PipelineResult& b = pb.Process(scene::Scene(level).Render(0.0).disparity, DemoGeometry(),
                                       geometry::RollPitch{0.0, kCalibrationPitch});
  ASSERT_GT(b.xh_map.TotalCount(), 5000u);
  const double total = static_cast<double>(b.xh_map.TotalCount());
  double difference = 0.0;
  for (std::size_t i = 0; i < a.xh_map.counts.size(); ++i) {
    difference += std::abs(static_cast<double>(a.xh_map.counts[i]) - b.xh_map.counts[i]);
  }
  EXPECT_LT(difference, 0.08 * total);
  // Every large detection of one has a counterpart in the other (small
  // side faces may join their box in one and stand alone in the other).
  for (const auto& [x, y] : {std::pair(&a, &b), std::pair(&b, &a)}) {
    for (const Detection& d : x->detections) {
      if (d.pixel_count < 1000) continue;
      double best = 1e9;
      for (const Detection& e : y->detections)
        best = std::min(best, std::hypot(d.x_m - e.x_m, d.y_m - e.y_m));
      EXPECT_LE(best, kGridCellM) << "detection at (" << d.x_m << ", " << d.y_m << ")";
    }
  }
}

}  // namespace
}  // namespace xhmap::xh
