#include "services/camera/camera_service_options.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "services/camera/stereo/camera_options.h"
#include "services/common/testing/error_of.h"

namespace xhmap::camera {
namespace {

using xhmap::testing::ErrorOf;

constexpr double kPrecision = 1e-12;

// A rectified-files camera section: no mounting of its own.
constexpr const char* kFilesCamera =
    "camera:\n"
    "  source: {type: files, files: {left_pattern: l_%d.png, right_pattern: r_%d.png}}\n"
    "  camera: {focal_px: 100.0, baseline_m: 0.1, cx_px: 31.5, cy_px: 23.5, width: 64, "
    "height: 48}\n";

// A scene camera section with the scene's mounting inline.
constexpr const char* kSceneCamera =
    "camera:\n"
    "  source:\n"
    "    type: scene\n"
    "    scene:\n"
    "      scene:\n"
    "        camera: {focal_px: 486.0, baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5, "
    "width: 640, height: 480}\n"
    "        mounting: {height_m: 0.7, pitch_rad: 0.1, roll_deg: 2.0}\n";

CameraServiceOptions Load(const std::string& camera, const std::string& rest) {
  const config::Dictionary root = config::Dictionary::LoadString(camera + rest, "camera.yaml");
  const stereo::CameraOptions c = stereo::CreateCameraOptions(root.GetDictionary("camera"));
  CameraServiceOptions o = CreateCameraServiceOptions(root, c);
  root.CheckAllKeysUsed();
  return o;
}

std::string ErrorLoading(const std::string& camera, const std::string& rest) {
  return ErrorOf<config::ConfigError>([&] { Load(camera, rest); });
}

TEST(CameraServiceOptionsTest, DefaultFramesAreTheSharedNames) {
  const CameraServiceOptions o = Load(kFilesCamera, "");
  EXPECT_EQ(o.frames.base, "base_link");
  EXPECT_EQ(o.frames.camera, "camera_link");
  EXPECT_EQ(o.frames.optical, "camera_left_optical_frame");
  EXPECT_FALSE(o.mounting.has_value());
  EXPECT_FALSE(o.publish_left_image);
}

TEST(CameraServiceOptionsTest, ReadsFramesAndMounting) {
  const CameraServiceOptions o =
      Load(kFilesCamera,
           "frames: {base: robot1/base_link, camera: robot1/stereo, optical: robot1/stereo_opt}\n"
           "mounting: {height_m: 0.45, pitch_deg: 10.0}\n");
  EXPECT_EQ(o.frames.base, "robot1/base_link");
  EXPECT_EQ(o.frames.camera, "robot1/stereo");
  EXPECT_EQ(o.frames.optical, "robot1/stereo_opt");
  ASSERT_TRUE(o.mounting.has_value());
  EXPECT_NEAR(o.mounting->height_m, 0.45, kPrecision);
  EXPECT_NEAR(o.mounting->pitch_rad, 10.0 * M_PI / 180.0, kPrecision);
  EXPECT_NEAR(o.mounting->roll_rad, 0.0, kPrecision);
}

TEST(CameraServiceOptionsTest, SceneBringsItsMounting) {
  const CameraServiceOptions o = Load(kSceneCamera, "");
  ASSERT_TRUE(o.mounting.has_value());
  EXPECT_NEAR(o.mounting->height_m, 0.7, kPrecision);
  EXPECT_NEAR(o.mounting->pitch_rad, 0.1, kPrecision);
  EXPECT_NEAR(o.mounting->roll_rad, 2.0 * M_PI / 180.0, kPrecision);
  EXPECT_NE(ErrorLoading(kSceneCamera, "mounting: {height_m: 0.5}\n")
                .find("mounting: not with a scene source"),
            std::string::npos);
}

TEST(CameraServiceOptionsTest, RefusesBadFrameIds) {
  EXPECT_EQ(ErrorLoading(kFilesCamera, "frames: {optical: ''}\n"),
            "camera.yaml: frames.optical: got '', expected a non-empty frame id");
  EXPECT_NE(ErrorLoading(kFilesCamera, "frames: {base: /base_link}\n").find("leading '/'"),
            std::string::npos);
  EXPECT_NE(ErrorLoading(kFilesCamera, "frames: {camera: base_link}\n")
                .find("frames: expected three different frame ids"),
            std::string::npos);
  EXPECT_NE(ErrorLoading(kFilesCamera, "frames: {cam: x}\n").find("frames.cam: unknown key"),
            std::string::npos);
  // The old single key is gone: an unknown key, not silently ignored.
  EXPECT_NE(ErrorLoading(kFilesCamera, "frame_id: stereo_left\n").find("frame_id"),
            std::string::npos);
}

// The mounting's limits, just inside and just outside.
TEST(CameraServiceOptionsTest, MountingLimits) {
  EXPECT_EQ(ErrorLoading(kFilesCamera, "mounting: {height_m: 0.01, pitch_deg: 60}\n"), "");
  EXPECT_EQ(ErrorLoading(kFilesCamera, "mounting: {height_m: 10, roll_deg: -90}\n"), "");
  EXPECT_NE(ErrorLoading(kFilesCamera, "mounting: {height_m: 0.009}\n").find("mounting.height_m"),
            std::string::npos);
  EXPECT_NE(ErrorLoading(kFilesCamera, "mounting: {height_m: 0.5, pitch_deg: 60.001}\n")
                .find("mounting.pitch_deg"),
            std::string::npos);
  EXPECT_NE(ErrorLoading(kFilesCamera, "mounting: {height_m: 0.5, roll_deg: -90.001}\n")
                .find("mounting.roll_deg"),
            std::string::npos);
  EXPECT_NE(ErrorLoading(kFilesCamera, "mounting: {pitch_deg: 5}\n").find("mounting.height_m"),
            std::string::npos);
}

}  // namespace
}  // namespace xhmap::camera
