#include "services/camera/scene/scene_options.h"
#include "services/common/geometry/angles.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/testing/temp_dir.h"

namespace xhmap::scene {
namespace {

constexpr double kPrecision = 1e-9;

std::string ScenesDir() { return XHMAP_SCENES_DIR; }

std::vector<std::string> SceneFiles() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(ScenesDir())) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  return files;
}

// The same steps as LoadSceneFile, from a string.
SceneOptions FromString(const std::string& yaml) {
  const config::Dictionary d = config::Dictionary::LoadString(yaml, "test.yaml");
  SceneOptions o = CreateSceneOptions(d);
  d.CheckAllKeysUsed();
  return o;
}

const char* const kCamera = R"(
camera: {focal_px: 486.0, baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5, width: 640, height: 480}
)";

TEST(SceneOptionsTest, EveryShippedSceneLoadsAndRenders) {
  const std::vector<std::string> files = SceneFiles();
  ASSERT_GE(files.size(), 5u) << "in " << ScenesDir();
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const SceneOptions o = LoadSceneFile(path);
    const Frame f = Scene(o).Render(0.0);
    EXPECT_EQ(f.disparity.cols, o.camera.width);
    EXPECT_GT(cv::countNonZero(f.disparity), f.disparity.total() / 4);
  }
}

TEST(SceneOptionsTest, DemoSceneIsAsSpecified) {
  const SceneOptions o = LoadSceneFile(ScenesDir() + "/demo.yaml");
  EXPECT_NEAR(o.camera.focal_px, 486.0, kPrecision);
  EXPECT_NEAR(o.camera.baseline_m, 0.12, kPrecision);
  EXPECT_NEAR(o.camera.cx_px, 319.5, kPrecision);
  EXPECT_NEAR(o.camera.cy_px, 239.5, kPrecision);
  EXPECT_EQ(o.camera.width, 640);
  EXPECT_EQ(o.camera.height, 480);
  EXPECT_NEAR(o.mounting.height_m, 0.6, kPrecision);
  EXPECT_NEAR(o.mounting.pitch_rad, 0.1, kPrecision);
  EXPECT_NEAR(o.mounting.roll_rad, 0.0, kPrecision);
  const std::size_t n = o.boxes.size() + o.cylinders.size();
  EXPECT_GE(n, 3u);
  EXPECT_LE(n, 4u);
  int moving = 0;
  const auto check = [&](const Eigen::Vector2d& c, const Eigen::Vector2d& v) {
    EXPECT_GE(c.x(), 1.5);
    EXPECT_LE(c.x(), 6.0);
    if (v.norm() > 0.0) {
      ++moving;
      EXPECT_LE(v.norm(), 0.3);  // slowly
    }
  };
  for (const Box& b : o.boxes) check(b.center_m, b.velocity_mps);
  for (const Cylinder& c : o.cylinders) check(c.center_m, c.velocity_mps);
  EXPECT_EQ(moving, 2);
  // The moving ones stay apart from each other and from the rest over 10 s.
  for (double t = 0.0; t <= 10.0; t += 0.5) {
    const std::vector<GroundTruthObstacle> g = GroundTruthAt(o, t);
    for (std::size_t i = 0; i < g.size(); ++i) {
      for (std::size_t j = i + 1; j < g.size(); ++j) {
        const double gap = (g[i].center_m - g[j].center_m).norm() -
                           0.5 * (g[i].footprint_m.norm() + g[j].footprint_m.norm());
        EXPECT_GT(gap, 0.3) << "obstacles " << i << " and " << j << " at t = " << t;
      }
    }
  }
  EXPECT_GT(o.noise.disparity_sigma_px, 0.0);
  EXPECT_LT(o.noise.disparity_sigma_px, 0.5);
  // Every obstacle is in view at the start and after 10 s.
  const Scene scene(o);
  for (const double t : {0.0, 10.0}) {
    const Frame f = scene.Render(t);
    for (int i = 0; i < scene.obstacle_count(); ++i) {
      EXPECT_GT(cv::countNonZero(f.label == kLabelObstacleBase + i), 200)
          << "obstacle " << i << " at t = " << t;
    }
  }
}

TEST(SceneOptionsTest, TestScenesDifferFromTheDemoAsNamed) {
  const SceneOptions demo = LoadSceneFile(ScenesDir() + "/demo.yaml");
  const SceneOptions rolled = LoadSceneFile(ScenesDir() + "/rolled.yaml");
  const SceneOptions pitched = LoadSceneFile(ScenesDir() + "/pitched.yaml");
  const SceneOptions empty = LoadSceneFile(ScenesDir() + "/empty_floor.yaml");
  const SceneOptions cluttered = LoadSceneFile(ScenesDir() + "/cluttered.yaml");
  EXPECT_NEAR(rolled.mounting.roll_rad, 10.0 * geometry::kRadPerDeg, 1e-12);
  EXPECT_NEAR(rolled.mounting.pitch_rad, demo.mounting.pitch_rad, 1e-12);
  EXPECT_NEAR(pitched.mounting.pitch_rad - demo.mounting.pitch_rad, 4.0 * geometry::kRadPerDeg,
              1e-6);
  EXPECT_NEAR(pitched.mounting.roll_rad, 0.0, 1e-12);
  EXPECT_TRUE(empty.boxes.empty());
  EXPECT_TRUE(empty.cylinders.empty());
  EXPECT_GT(cluttered.boxes.size() + cluttered.cylinders.size(), 6u);
}

TEST(SceneOptionsTest, ReadsEveryKey) {
  const SceneOptions o = FromString(std::string(kCamera) + R"(
mounting: {height_m: 0.7, pitch_deg: 5.0, roll_rad: -0.1}
noise: {disparity_sigma_px: 0.2, dropout_fraction: 0.03, image_sigma: 1.5, seed: 9}
max_range_m: 15.0
boxes:
  - {center_m: [2.0, 0.5], size_m: [0.3, 0.4, 0.5], yaw_deg: 30.0, velocity_mps: [0.1, -0.2]}
  - {center_m: [3.0, -0.5], size_m: [0.3, 0.4, 0.5], yaw_rad: 0.25}
cylinders:
  - {center_m: [4.0, 0.0], radius_m: 0.2, height_m: 0.9, velocity_mps: [-0.1, 0.0]}
)");
  EXPECT_NEAR(o.mounting.height_m, 0.7, kPrecision);
  EXPECT_NEAR(o.mounting.pitch_rad, 5.0 * geometry::kRadPerDeg, kPrecision);
  EXPECT_NEAR(o.mounting.roll_rad, -0.1, kPrecision);
  EXPECT_NEAR(o.noise.disparity_sigma_px, 0.2, kPrecision);
  EXPECT_NEAR(o.noise.dropout_fraction, 0.03, kPrecision);
  EXPECT_NEAR(o.noise.image_sigma, 1.5, kPrecision);
  EXPECT_EQ(o.noise.seed, 9u);
  EXPECT_NEAR(o.max_range_m, 15.0, kPrecision);
  ASSERT_EQ(o.boxes.size(), 2u);
  EXPECT_NEAR(o.boxes[0].center_m.y(), 0.5, kPrecision);
  EXPECT_NEAR(o.boxes[0].size_m.z(), 0.5, kPrecision);
  EXPECT_NEAR(o.boxes[0].yaw_rad, 30.0 * geometry::kRadPerDeg, kPrecision);
  EXPECT_NEAR(o.boxes[0].velocity_mps.y(), -0.2, kPrecision);
  EXPECT_NEAR(o.boxes[1].yaw_rad, 0.25, kPrecision);
  EXPECT_NEAR(o.boxes[1].velocity_mps.norm(), 0.0, kPrecision);
  ASSERT_EQ(o.cylinders.size(), 1u);
  EXPECT_NEAR(o.cylinders[0].radius_m, 0.2, kPrecision);
  EXPECT_NEAR(o.cylinders[0].height_m, 0.9, kPrecision);
  EXPECT_NEAR(o.cylinders[0].velocity_mps.x(), -0.1, kPrecision);
}

TEST(SceneOptionsTest, OptionalSectionsDefault) {
  const SceneOptions o = FromString(std::string(kCamera) + "mounting: {height_m: 0.5}\n");
  EXPECT_NEAR(o.mounting.pitch_rad, 0.0, kPrecision);
  EXPECT_NEAR(o.mounting.roll_rad, 0.0, kPrecision);
  EXPECT_NEAR(o.noise.disparity_sigma_px, 0.0, kPrecision);
  EXPECT_NEAR(o.max_range_m, 20.0, kPrecision);
  EXPECT_TRUE(o.boxes.empty());
  EXPECT_TRUE(o.cylinders.empty());
}

TEST(SceneOptionsTest, CreateLeavesUnknownKeysToTheCaller) {
  const config::Dictionary d = config::Dictionary::LoadString(
      std::string(kCamera) + "mounting: {height_m: 0.5}\nother_tool: {x: 1}\n", "test.yaml");
  EXPECT_NO_THROW(CreateSceneOptions(d));
  EXPECT_THROW(d.CheckAllKeysUsed(), config::ConfigError);
}

struct BadScene {
  const char* name;
  std::string yaml;      // appended to the camera section unless it replaces it
  const char* key_path;  // must appear in the message
  bool with_camera = true;
};

class SceneBadFileTest : public ::testing::TestWithParam<BadScene> {};

TEST_P(SceneBadFileTest, FailsNamingTheKeyPath) {
  const BadScene& bad = GetParam();
  const std::string yaml = (bad.with_camera ? std::string(kCamera) : std::string()) + bad.yaml;
  try {
    FromString(yaml);
    FAIL() << "accepted:\n" << yaml;
  } catch (const config::ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(bad.key_path), std::string::npos) << message;
    EXPECT_NE(message.find("test.yaml"), std::string::npos) << message;
  }
}

const char* const kMount = "mounting: {height_m: 0.6}\n";

INSTANTIATE_TEST_SUITE_P(
    Table, SceneBadFileTest,
    ::testing::Values(
        BadScene{"unknown_top_key", std::string(kMount) + "colour: red\n", "colour"},
        BadScene{"unknown_box_key",
                 std::string(kMount) +
                     "boxes:\n  - {center_m: [2, 0], size_m: [1, 1, 1], colour: red}\n",
                 "boxes[0].colour"},
        BadScene{"unknown_mounting_key", "mounting: {height_m: 0.6, pitch_degs: 3}\n",
                 "mounting.pitch_degs"},
        BadScene{"missing_camera", kMount, "camera", false},
        BadScene{"missing_focal",
                 std::string("camera: {baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5, width: "
                             "640, height: 480}\n") +
                     kMount,
                 "camera.focal_px", false},
        BadScene{"focal_not_a_number",
                 std::string("camera: {focal_px: wide, baseline_m: 0.12, cx_px: 319.5, cy_px: "
                             "239.5, width: 640, height: 480}\n") +
                     kMount,
                 "camera.focal_px", false},
        BadScene{"width_not_an_integer",
                 std::string("camera: {focal_px: 486, baseline_m: 0.12, cx_px: 319.5, cy_px: "
                             "239.5, width: 640.5, height: 480}\n") +
                     kMount,
                 "camera.width", false},
        BadScene{"principal_point_outside",
                 std::string("camera: {focal_px: 486, baseline_m: 0.12, cx_px: 700, cy_px: "
                             "239.5, width: 640, height: 480}\n") +
                     kMount,
                 "camera.cx_px", false},
        BadScene{"negative_height", "mounting: {height_m: -0.6}\n", "mounting.height_m"},
        BadScene{"pitch_out_of_range", "mounting: {height_m: 0.6, pitch_deg: 95}\n",
                 "mounting.pitch_deg"},
        BadScene{"pitch_twice", "mounting: {height_m: 0.6, pitch_deg: 5, pitch_rad: 0.1}\n",
                 "mounting.pitch_deg"},
        BadScene{"dropout_above_one", std::string(kMount) + "noise: {dropout_fraction: 1.5}\n",
                 "noise.dropout_fraction"},
        BadScene{"negative_seed", std::string(kMount) + "noise: {seed: -3}\n", "noise.seed"},
        BadScene{"max_range_zero", std::string(kMount) + "max_range_m: 0\n", "max_range_m"},
        BadScene{"boxes_not_a_list", std::string(kMount) + "boxes: {center_m: [2, 0]}\n", "boxes"},
        BadScene{"size_too_short",
                 std::string(kMount) + "boxes:\n  - {center_m: [2, 0], size_m: [1, 1]}\n",
                 "boxes[0].size_m"},
        BadScene{"size_not_positive",
                 std::string(kMount) + "boxes:\n  - {center_m: [2, 0], size_m: [1, 0, 1]}\n",
                 "boxes[0].size_m[1]"},
        BadScene{"center_too_long",
                 std::string(kMount) + "boxes:\n  - {center_m: [2, 0, 0], size_m: [1, 1, 1]}\n",
                 "boxes[0].center_m"},
        BadScene{"velocity_wrong_length",
                 std::string(kMount) +
                     "cylinders:\n  - {center_m: [2, 0], radius_m: 0.2, height_m: 1, "
                     "velocity_mps: [1]}\n",
                 "cylinders[0].velocity_mps"},
        BadScene{
            "radius_zero",
            std::string(kMount) + "cylinders:\n  - {center_m: [2, 0], radius_m: 0, height_m: 1}\n",
            "cylinders[0].radius_m"},
        BadScene{"second_cylinder_missing_height",
                 std::string(kMount) +
                     "cylinders:\n  - {center_m: [2, 0], radius_m: 0.2, height_m: 1}\n"
                     "  - {center_m: [3, 0], radius_m: 0.2}\n",
                 "cylinders[1].height_m"}),
    [](const ::testing::TestParamInfo<BadScene>& info) { return std::string(info.param.name); });

// --- Ground shape and roll motion ---------------------------------------------------

TEST(SceneOptionsTest, ReadsGroundAndRollMotion) {
  const SceneOptions o = FromString(std::string(kCamera) + R"(
mounting:
  height_m: 0.6
  roll_deg: 2.0
  roll_motion: {amplitude_deg: 5.0, frequency_hz: 2.0, phase_deg: 30.0}
ground:
  segments:
    - {start_x_m: 3.0, slope_deg: 5.0, step_m: 0.0}
    - {start_x_m: 4.5, slope_rad: -0.1, step_m: 0.12}
    - {start_x_m: 7.0}
  cross_slope_deg: -3.0
  end_x_m: 9.5
)");
  const double deg = geometry::kRadPerDeg;
  EXPECT_NEAR(o.mounting.roll_rad, 2.0 * deg, kPrecision);
  EXPECT_NEAR(o.roll_motion.amplitude_rad, 5.0 * deg, kPrecision);
  EXPECT_NEAR(o.roll_motion.frequency_hz, 2.0, kPrecision);
  EXPECT_NEAR(o.roll_motion.phase_rad, 30.0 * deg, kPrecision);
  ASSERT_EQ(o.ground.segments.size(), 3u);
  EXPECT_NEAR(o.ground.segments[0].start_x_m, 3.0, kPrecision);
  EXPECT_NEAR(o.ground.segments[0].slope_rad, 5.0 * deg, kPrecision);
  EXPECT_NEAR(o.ground.segments[0].step_m, 0.0, kPrecision);
  EXPECT_NEAR(o.ground.segments[1].start_x_m, 4.5, kPrecision);
  EXPECT_NEAR(o.ground.segments[1].slope_rad, -0.1, kPrecision);
  EXPECT_NEAR(o.ground.segments[1].step_m, 0.12, kPrecision);
  EXPECT_NEAR(o.ground.segments[2].slope_rad, 0.0, kPrecision);
  EXPECT_NEAR(o.ground.segments[2].step_m, 0.0, kPrecision);
  EXPECT_NEAR(o.ground.cross_slope_rad, -3.0 * deg, kPrecision);
  EXPECT_NEAR(o.ground.end_x_m, 9.5, kPrecision);
  // In radians too.
  const SceneOptions r = FromString(std::string(kCamera) + R"(
mounting:
  height_m: 0.6
  roll_motion: {amplitude_rad: 0.05, frequency_hz: 0.5, phase_rad: -1.0}
ground: {cross_slope_rad: 0.2}
)");
  EXPECT_NEAR(r.roll_motion.amplitude_rad, 0.05, kPrecision);
  EXPECT_NEAR(r.roll_motion.phase_rad, -1.0, kPrecision);
  EXPECT_NEAR(r.ground.cross_slope_rad, 0.2, kPrecision);
  EXPECT_TRUE(r.ground.segments.empty());
  EXPECT_EQ(r.ground.end_x_m, std::numeric_limits<double>::infinity());
}

TEST(SceneOptionsTest, WithoutGroundOrRollMotionTheFloorIsFlatAndStill) {
  const SceneOptions o = FromString(std::string(kCamera) + "mounting: {height_m: 0.5}\n");
  EXPECT_TRUE(o.ground.segments.empty());
  EXPECT_EQ(o.ground.cross_slope_rad, 0.0);
  EXPECT_EQ(o.ground.end_x_m, std::numeric_limits<double>::infinity());
  EXPECT_EQ(o.roll_motion.amplitude_rad, 0.0);
  EXPECT_EQ(o.roll_motion.frequency_hz, 0.0);
}

TEST(SceneOptionsTest, BoundsJustInsideAreTaken) {
  const SceneOptions o = FromString(std::string(kCamera) + R"(
mounting:
  height_m: 0.6
  roll_motion: {amplitude_deg: 29.9, frequency_hz: 50.0}
ground:
  segments:
    - {start_x_m: 3.0, slope_deg: 79.9}
    - {start_x_m: 3.001, slope_deg: -79.9, step_m: -10.0}
  cross_slope_deg: 44.9
  end_x_m: 0.001
)");
  EXPECT_NEAR(o.ground.segments[0].slope_rad, 79.9 * geometry::kRadPerDeg, kPrecision);
  EXPECT_NEAR(o.ground.segments[1].start_x_m, 3.001, kPrecision);
  EXPECT_NEAR(o.ground.cross_slope_rad, 44.9 * geometry::kRadPerDeg, kPrecision);
  EXPECT_NEAR(o.ground.end_x_m, 0.001, kPrecision);
  EXPECT_NEAR(o.roll_motion.amplitude_rad, 29.9 * geometry::kRadPerDeg, kPrecision);
  EXPECT_NEAR(o.roll_motion.frequency_hz, 50.0, kPrecision);
}

TEST(SceneOptionsTest, GroundAndRollScenesAreAsNamed) {
  const double deg = geometry::kRadPerDeg;
  const SceneOptions up = LoadSceneFile(ScenesDir() + "/ramp_up.yaml");
  ASSERT_EQ(up.ground.segments.size(), 1u);
  EXPECT_NEAR(up.ground.segments[0].start_x_m, 3.0, kPrecision);
  EXPECT_NEAR(up.ground.segments[0].slope_rad, 5.0 * deg, kPrecision);
  bool box_on_ramp = false;
  for (const GroundTruthObstacle& g : GroundTruthAt(up, 0.0)) {
    box_on_ramp = box_on_ramp || (g.index < static_cast<int>(up.boxes.size()) && g.base_z_m > 0.05);
  }
  EXPECT_TRUE(box_on_ramp);
  const SceneOptions down = LoadSceneFile(ScenesDir() + "/ramp_down.yaml");
  ASSERT_EQ(down.ground.segments.size(), 1u);
  EXPECT_NEAR(down.ground.segments[0].slope_rad, -5.0 * deg, kPrecision);
  const SceneOptions kerb = LoadSceneFile(ScenesDir() + "/kerb.yaml");
  ASSERT_EQ(kerb.ground.segments.size(), 1u);
  EXPECT_NEAR(kerb.ground.segments[0].start_x_m, 3.0, kPrecision);
  EXPECT_NEAR(kerb.ground.segments[0].step_m, 0.12, kPrecision);
  EXPECT_NEAR(kerb.ground.segments[0].slope_rad, 0.0, kPrecision);
  EXPECT_EQ(kerb.ground.cross_slope_rad, 0.0);
  const SceneOptions drop = LoadSceneFile(ScenesDir() + "/drop_off.yaml");
  EXPECT_TRUE(drop.ground.segments.empty());
  EXPECT_NEAR(drop.ground.end_x_m, 6.0, kPrecision);
  const SceneOptions rolling = LoadSceneFile(ScenesDir() + "/roll_oscillation.yaml");
  EXPECT_NEAR(rolling.roll_motion.amplitude_rad, 5.0 * deg, kPrecision);
  EXPECT_NEAR(rolling.roll_motion.frequency_hz, 2.0, kPrecision);
  EXPECT_TRUE(rolling.ground.segments.empty());
}

const char* const kGroundMount = "mounting: {height_m: 0.6}\nground:\n";

INSTANTIATE_TEST_SUITE_P(
    GroundAndRoll, SceneBadFileTest,
    ::testing::Values(
        BadScene{"unknown_ground_key", std::string(kGroundMount) + "  slopes: 1\n",
                 "ground.slopes"},
        BadScene{"unknown_segment_key",
                 std::string(kGroundMount) + "  segments:\n    - {start_x_m: 3, kerb_m: 0.1}\n",
                 "ground.segments[0].kerb_m"},
        BadScene{"segments_not_a_list", std::string(kGroundMount) + "  segments: {start_x_m: 3}\n",
                 "ground.segments"},
        BadScene{"segment_without_start",
                 std::string(kGroundMount) + "  segments:\n    - {slope_deg: 3}\n",
                 "ground.segments[0].start_x_m"},
        BadScene{"slope_at_80_deg",
                 std::string(kGroundMount) + "  segments:\n    - {start_x_m: 3, slope_deg: 80}\n",
                 "ground.segments[0].slope_deg"},
        BadScene{"slope_at_minus_80_deg",
                 std::string(kGroundMount) + "  segments:\n    - {start_x_m: 3, slope_deg: -80}\n",
                 "ground.segments[0].slope_deg"},
        BadScene{"slope_rad_beyond_80_deg",
                 std::string(kGroundMount) + "  segments:\n    - {start_x_m: 3, slope_rad: 1.4}\n",
                 "ground.segments[0].slope_rad"},
        BadScene{"slope_twice",
                 std::string(kGroundMount) +
                     "  segments:\n    - {start_x_m: 3, slope_rad: 0.1, slope_deg: 5}\n",
                 "ground.segments[0].slope_deg"},
        BadScene{"step_too_high",
                 std::string(kGroundMount) + "  segments:\n    - {start_x_m: 3, step_m: 10.5}\n",
                 "ground.segments[0].step_m"},
        BadScene{
            "segments_unsorted",
            std::string(kGroundMount) + "  segments:\n    - {start_x_m: 3}\n    - {start_x_m: 2}\n",
            "ground.segments[1].start_x_m"},
        BadScene{
            "segments_at_one_x",
            std::string(kGroundMount) + "  segments:\n    - {start_x_m: 3}\n    - {start_x_m: 3}\n",
            "ground.segments[1].start_x_m"},
        BadScene{"cross_slope_at_45_deg", std::string(kGroundMount) + "  cross_slope_deg: 45\n",
                 "ground.cross_slope_deg"},
        BadScene{"end_at_zero", std::string(kGroundMount) + "  end_x_m: 0\n", "ground.end_x_m"},
        BadScene{"end_not_a_number", std::string(kGroundMount) + "  end_x_m: far\n",
                 "ground.end_x_m"},
        BadScene{"floor_above_the_camera",
                 std::string(kGroundMount) + "  segments:\n    - {start_x_m: -1, step_m: 0.7}\n",
                 "the left camera must be above the floor"},
        BadScene{"unknown_roll_motion_key",
                 "mounting:\n  height_m: 0.6\n  roll_motion: {amplitude_deg: 5, frequency_hz: 2, "
                 "period_s: 0.5}\n",
                 "mounting.roll_motion.period_s"},
        BadScene{
            "amplitude_at_30_deg",
            "mounting:\n  height_m: 0.6\n  roll_motion: {amplitude_deg: 30, frequency_hz: 2}\n",
            "mounting.roll_motion.amplitude_deg"},
        BadScene{
            "amplitude_negative",
            "mounting:\n  height_m: 0.6\n  roll_motion: {amplitude_deg: -1, frequency_hz: 2}\n",
            "mounting.roll_motion.amplitude_deg"},
        BadScene{"amplitude_missing",
                 "mounting:\n  height_m: 0.6\n  roll_motion: {frequency_hz: 2}\n",
                 "mounting.roll_motion.amplitude_deg"},
        BadScene{"frequency_above_50_hz",
                 "mounting:\n  height_m: 0.6\n  roll_motion: {amplitude_deg: 5, frequency_hz: "
                 "50.5}\n",
                 "mounting.roll_motion.frequency_hz"},
        BadScene{"frequency_missing",
                 "mounting:\n  height_m: 0.6\n  roll_motion: {amplitude_deg: 5}\n",
                 "mounting.roll_motion.frequency_hz"}),
    [](const ::testing::TestParamInfo<BadScene>& info) { return std::string(info.param.name); });

TEST(SceneOptionsTest, LoadSceneFileNamesTheFile) {
  const xhmap::testing::TempDir dir("scene_options");
  const std::string path = dir.File("bad.yaml");
  {
    std::ofstream out(path);
    out << kCamera << kMount << "boxes:\n  - {center_m: [2, 0], size_m: [1, 1, 1], yaw: 3}\n";
  }
  try {
    LoadSceneFile(path);
    FAIL() << "accepted an unknown key";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("boxes[0].yaw"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(LoadSceneFile(path), config::ConfigError);  // now missing
}

}  // namespace
}  // namespace xhmap::scene
