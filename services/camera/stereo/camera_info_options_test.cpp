#include "services/camera/stereo/camera_info_options.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "services/camera/stereo/stereo_test_util.h"
#include "services/common/testing/error_of.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::stereo {
namespace {

constexpr double kPrecision = 1e-9;

// A camera_info file as the ROS camera calibrator writes it.
std::string CameraInfoYaml(const std::string& name, double tx) {
  return "image_width: 640\n"
         "image_height: 480\n"
         "camera_name: " +
         name +
         "\n"
         "camera_matrix:\n"
         "  rows: 3\n"
         "  cols: 3\n"
         "  data: [490.5, 0, 321.0, 0, 489.5, 238.0, 0, 0, 1]\n"
         "distortion_model: plumb_bob\n"
         "distortion_coefficients:\n"
         "  rows: 1\n"
         "  cols: 5\n"
         "  data: [-0.28, 0.09, 0.0004, -0.0003, 0.0]\n"
         "rectification_matrix:\n"
         "  rows: 3\n"
         "  cols: 3\n"
         "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
         "projection_matrix:\n"
         "  rows: 3\n"
         "  cols: 4\n"
         "  data: [470.0, 0, 318.0, " +
         std::to_string(tx) + ", 0, 470.0, 240.0, 0, 0, 0, 1, 0]\n";
}

std::string LoadError(const std::string& yaml) {
  return xhmap::testing::ErrorOf<config::ConfigError>(
      [&] { CreateCameraInfo(config::Dictionary::LoadString(yaml, "info.yaml")); });
}

TEST(CameraInfoTest, ReadsEveryMatrix) {
  const CameraInfo info =
      CreateCameraInfo(config::Dictionary::LoadString(CameraInfoYaml("left", 0)));
  EXPECT_EQ(info.image_size, cv::Size(640, 480));
  EXPECT_EQ(info.camera_name, "left");
  EXPECT_NEAR(info.k.at<double>(0, 0), 490.5, kPrecision);
  EXPECT_NEAR(info.k.at<double>(1, 2), 238.0, kPrecision);
  EXPECT_EQ(info.d.cols, 5);
  EXPECT_NEAR(info.d.at<double>(0, 1), 0.09, kPrecision);
  EXPECT_NEAR(info.r.at<double>(2, 2), 1.0, kPrecision);
  ASSERT_EQ(info.p.rows, 3);
  ASSERT_EQ(info.p.cols, 4);
  EXPECT_NEAR(info.p.at<double>(0, 2), 318.0, kPrecision);
}

TEST(CameraInfoTest, PairGivesTheRectifiedBaseline) {
  const xhmap::testing::TempDir dir("camera_info");
  std::ofstream(dir.File("left.yaml")) << CameraInfoYaml("left", 0.0);
  std::ofstream(dir.File("right.yaml")) << CameraInfoYaml("right", -470.0 * 0.12);
  const StereoCalibration c =
      LoadRosStereoCalibration(dir.File("left.yaml"), dir.File("right.yaml"));
  const geometry::StereoCamera camera = RectifiedCamera(c);
  EXPECT_NEAR(camera.focal_px, 470.0, kPrecision);
  EXPECT_NEAR(camera.baseline_m, 0.12, kPrecision);
  EXPECT_NEAR(camera.cx_px, 318.0, kPrecision);
  EXPECT_NEAR(camera.cy_px, 240.0, kPrecision);
  EXPECT_NO_THROW(Rectifier{c});
  // Both files on the left: no baseline.
  EXPECT_THROW(LoadRosStereoCalibration(dir.File("left.yaml"), dir.File("left.yaml")),
               config::ConfigError);
}

TEST(CameraInfoTest, ErrorsNameTheKey) {
  std::string yaml = CameraInfoYaml("left", 0);
  yaml.replace(yaml.find("cols: 4"), 7, "cols: 3");
  EXPECT_NE(LoadError(yaml).find("projection_matrix.cols"), std::string::npos) << LoadError(yaml);

  yaml = CameraInfoYaml("left", 0);
  yaml.replace(yaml.find("[1, 0, 0, 0, 1, 0, 0, 0, 1]"), 27, "[1, 0, 0, 0, 1, 0, 0, 0]");
  EXPECT_NE(LoadError(yaml).find("rectification_matrix.data"), std::string::npos)
      << LoadError(yaml);

  yaml = CameraInfoYaml("left", 0);
  yaml.replace(yaml.find("plumb_bob"), 9, "equidistant");
  EXPECT_NE(LoadError(yaml).find("distortion_model"), std::string::npos) << LoadError(yaml);

  yaml = CameraInfoYaml("left", 0);
  yaml.replace(yaml.find("image_width: 640\n"), 17, "");
  EXPECT_NE(LoadError(yaml).find("image_width"), std::string::npos) << LoadError(yaml);

  const xhmap::testing::TempDir dir("camera_info_unknown");
  std::ofstream(dir.File("extra.yaml")) << CameraInfoYaml("left", 0) << "lens: wide\n";
  try {
    LoadCameraInfoFile(dir.File("extra.yaml"));
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lens"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace xhmap::stereo
