#include "services/camera/stereo/camera_options.h"

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/camera/stereo/linked_media_sources.h"
#include "services/camera/stereo/stereo_test_util.h"
#include "services/common/mcap/mcap_writer.h"
#include "services/common/testing/error_of.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::stereo {
namespace {

constexpr double kPrecision = 1e-9;

const char kInlineScene[] =
    "    scene:\n"
    "      camera: {focal_px: 486.0, baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5,"
    " width: 640, height: 480}\n"
    "      mounting: {height_m: 0.6, pitch_rad: 0.1}\n"
    "      boxes: [{center_m: [2.5, 0.0], size_m: [0.4, 0.4, 0.6]}]\n";

const char kRectifiedCamera[] =
    "camera: {focal_px: 486.0, baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5,"
    " width: 640, height: 480}\n";

std::string SceneYaml(const std::string& extra = "") {
  return std::string("source:\n  type: scene\n  scene:\n") + kInlineScene + extra;
}

// Loads YAML as a camera file would be, or returns the error message.
std::string LoadError(const std::string& yaml) {
  return xhmap::testing::ErrorOf<config::ConfigError>([&] {
    const auto d = config::Dictionary::LoadString(yaml, "camera.yaml");
    CreateCameraOptions(d);
    d.CheckAllKeysUsed();
  });
}

std::string ConfigDir() { return testing::SourceDir() + "/config"; }

TEST(CameraOptionsTest, ShippedDemoLoadsAndRuns) {
  if (testing::SourceDir().empty()) GTEST_SKIP() << "XHMAP_SOURCE_DIR is not set";
  // The service file holds the camera options in its camera: section.
  const CameraOptions o = CreateCameraOptions(
      config::Dictionary::LoadFile(ConfigDir() + "/camera.yaml").GetDictionary("camera"));
  EXPECT_EQ(o.source_type, SourceType::kScene);
  EXPECT_NEAR(o.rate_hz, 15.0, kPrecision);
  EXPECT_EQ(o.scene_source.mode, SceneSourceMode::kStereoPair);
  EXPECT_EQ(o.pipeline.matcher.algorithm, MatcherAlgorithm::kBlockMatching);
  EXPECT_EQ(o.scene.camera.width, 640);
  EXPECT_FALSE(o.pipeline.calibration);
  auto pipeline = CreateDisparityPipeline(o, nullptr);
  DisparityFrame frame;
  ASSERT_TRUE(pipeline->Next(&frame));
  EXPECT_EQ(frame.disparity.size(), cv::Size(640, 480));
  EXPECT_NEAR(frame.camera.focal_px, o.scene.camera.focal_px, kPrecision);
  EXPECT_GT(frame.valid_fraction, 0.5);
  // The demo's noisy images still match its (noisy) truth.
  const scene::Frame& truth = static_cast<SceneSource&>(pipeline->source()).last_render();
  const auto q =
      testing::CompareWithTruth(frame.disparity, truth.disparity, truth.label, frame.valid_window,
                                frame.range.max_px, [](std::uint16_t l) { return l != 0; });
  std::printf("demo: median error %.3f px, matched %.3f\n", q.median_error_px, q.matched_fraction);
  EXPECT_LT(q.median_error_px, 1.0);
  EXPECT_GT(q.matched_fraction, 0.7);
}

TEST(CameraOptionsTest, ShippedFilesExampleLoads) {
  if (testing::SourceDir().empty()) GTEST_SKIP() << "XHMAP_SOURCE_DIR is not set";
  const CameraOptions o = CreateCameraOptions(
      config::Dictionary::LoadFile(ConfigDir() + "/camera_files.yaml").GetDictionary("camera"));
  EXPECT_EQ(o.source_type, SourceType::kFiles);
  ASSERT_TRUE(o.pipeline.calibration);
  EXPECT_NEAR(o.pipeline.camera.baseline_m, 0.12, 1e-3);
  EXPECT_EQ(o.files.left.pattern, ConfigDir() + "/pairs/left_%06d.png");
  // The example folder of pairs is not shipped: opening says which file.
  try {
    CreateFrameSource(o, &LinkedMediaSources());
    FAIL() << "expected a SourceError";
  } catch (const SourceError& e) {
    EXPECT_NE(std::string(e.what()).find("left_%06d.png"), std::string::npos) << e.what();
  }
}

TEST(CameraOptionsTest, ReadsEverySourceType) {
  const xhmap::testing::TempDir dir("camera_options");
  {
    const auto o = CreateCameraOptions(config::Dictionary::LoadString(
        SceneYaml("    mode: ground_truth\n    num_frames: 5\n") + "rate_hz: 10\nloop: false\n"));
    EXPECT_EQ(o.scene_source.mode, SceneSourceMode::kGroundTruth);
    EXPECT_EQ(o.scene_source.num_frames, 5);
    EXPECT_FALSE(o.loop);
    EXPECT_EQ(o.scene.boxes.size(), 1u);
    EXPECT_NEAR(o.pipeline.camera.focal_px, 486.0, kPrecision);
  }
  {
    const auto o = CreateCameraOptions(config::Dictionary::LoadString(
        std::string("source:\n  type: files\n  files:\n    left_files: l/*.png\n"
                    "    right_files: r/*.png\n") +
        kRectifiedCamera));
    EXPECT_EQ(o.source_type, SourceType::kFiles);
    EXPECT_EQ(o.files.left.files, std::vector<std::string>{"l/*.png"});
    EXPECT_NEAR(o.pipeline.camera.baseline_m, 0.12, kPrecision);
  }
  {
    const auto o = CreateCameraOptions(config::Dictionary::LoadString(
        "source:\n  type: video\n  video:\n    layout: side_by_side\n    device: 2\n"
        "    width: 1280\n    height: 480\n    fps: 30\n"
        "calibration: {format: opencv, file: " +
        ConfigDir() +
        "/calibration/stereo_example.yaml}\n"
        "matcher: {algorithm: sgbm, block_size: 7, p1: 100, p2: 900, "
        "sgbm_mode: sgbm_3way}\n"));
    EXPECT_EQ(o.video.layout, VideoLayout::kSideBySide);
    EXPECT_EQ(o.video.left_device, "2");
    EXPECT_EQ(o.video.width, 1280);
    EXPECT_EQ(o.pipeline.matcher.algorithm, MatcherAlgorithm::kSemiGlobal);
    EXPECT_EQ(o.pipeline.matcher.block_size, 7);
    EXPECT_EQ(o.pipeline.matcher.p2, 900);
    EXPECT_EQ(o.pipeline.matcher.sgbm_mode, SgbmMode::kSgbm3Way);
    ASSERT_TRUE(o.pipeline.calibration);
  }
  {
    const auto o = CreateCameraOptions(config::Dictionary::LoadString(
        std::string("source:\n  type: replay\n  replay:\n    pattern: d_%04d.pfm\n"
                    "    start_index: 3\n    format: pfm\n") +
        kRectifiedCamera));
    EXPECT_EQ(o.source_type, SourceType::kReplay);
    EXPECT_EQ(o.replay.files.pattern, "d_%04d.pfm");
    EXPECT_EQ(o.replay.files.start_index, 3);
    EXPECT_EQ(o.replay.format, io::DisparityFormat::kPfm);
  }
}

TEST(CameraOptionsTest, ReadsAnMcapSourceAndRefusesWhatItDoesNotUse) {
  xhmap::testing::TempDir dir("camera_mcap");
  {
    mcap::McapWriter w(dir.File("run.mcap"), mcap::McapWriterOptions{});
    const std::uint16_t schema = w.AddSchema("stereo_msgs/msg/DisparityImage", "ros2msg", "");
    const std::uint8_t byte = 0;
    w.Write(w.AddChannel(schema, "/stereo/disparity", "cdr"), 0, 1, 1, &byte, 1);
  }
  const std::string section =
      "source:\n  type: mcap\n  mcap: {path: run.mcap, rate: 2, step: true}\n";
  const auto o =
      CreateCameraOptions(config::Dictionary::LoadFile(dir.Write("camera.yaml", section)));
  EXPECT_EQ(o.source_type, SourceType::kMcap);
  EXPECT_EQ(o.mcap.path, dir.File("run.mcap"));
  EXPECT_EQ(o.mcap.topic, "/stereo/disparity");
  EXPECT_DOUBLE_EQ(o.mcap.rate, 2.0);
  EXPECT_TRUE(o.mcap.step);
  EXPECT_FALSE(NeedsMediaSources(o.source_type));
  EXPECT_TRUE(IsRecordingPlayback(o.source_type));
  EXPECT_THROW(CreateFrameSource(o, nullptr), std::invalid_argument);
  for (const std::string& extra : {std::string(kRectifiedCamera), std::string("matcher: {}\n")}) {
    const std::string error = xhmap::testing::ErrorOf<config::ConfigError>([&] {
      CreateCameraOptions(config::Dictionary::LoadFile(dir.Write("camera.yaml", section + extra)));
    });
    EXPECT_NE(error.find("not used with source.type 'mcap'"), std::string::npos) << error;
  }
}

TEST(CameraOptionsTest, ReadsRosCalibrationWithPathsBesideTheFile) {
  const xhmap::testing::TempDir dir("camera_ros");
  const auto info = [](double tx) {
    return "image_width: 640\nimage_height: 480\n"
           "camera_matrix: {rows: 3, cols: 3, data: [480, 0, 320, 0, 480, 240, 0, 0, 1]}\n"
           "distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n"
           "rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n"
           "projection_matrix: {rows: 3, cols: 4, data: [480, 0, 320, " +
           std::to_string(tx) + ", 0, 480, 240, 0, 0, 0, 1, 0]}\n";
  };
  std::filesystem::create_directories(dir.path() / "calib");
  std::ofstream(dir.File("calib/left.yaml")) << info(0.0);
  std::ofstream(dir.File("calib/right.yaml")) << info(-48.0);
  std::ofstream(dir.File("camera.yaml"))
      << "source:\n  type: files\n  files:\n    left_pattern: img/l_%d.png\n"
         "    right_pattern: img/r_%d.png\n"
         "calibration: {format: ros, left: calib/left.yaml, right: calib/right.yaml}\n";
  const CameraOptions o = LoadCameraFile(dir.File("camera.yaml"));
  ASSERT_TRUE(o.pipeline.calibration);
  EXPECT_NEAR(o.pipeline.camera.baseline_m, 0.1, kPrecision);
  EXPECT_EQ(o.files.left.pattern, dir.File("img/l_%d.png"));
}

struct BadCase {
  const char* what;
  std::string yaml;
  std::string key;  // must appear in the message
};

TEST(CameraOptionsTest, BadFilesNameTheKey) {
  const std::string files = "source:\n  type: files\n  files:\n";
  const std::string pair = "    left_pattern: l_%d.png\n    right_pattern: r_%d.png\n";
  const std::vector<BadCase> cases = {
      {"unknown root key", SceneYaml() + "rat_hz: 3\n", "rat_hz"},
      {"unknown matcher key", SceneYaml() + "matcher: {blocksize: 9}\n", "matcher.blocksize"},
      {"unknown source type", "source: {type: camera}\n", "source.type"},
      {"no source", "rate_hz: 10\n", "source"},
      {"zero rate", SceneYaml() + "rate_hz: 0\n", "rate_hz"},
      {"num_disparities not a multiple of 16", SceneYaml() + "matcher: {num_disparities: 40}\n",
       "matcher.num_disparities"},
      {"even block", SceneYaml() + "matcher: {block_size: 14}\n", "matcher.block_size"},
      {"block too small for bm", SceneYaml() + "matcher: {block_size: 3}\n", "matcher.block_size"},
      {"uniqueness above 100", SceneYaml() + "matcher: {uniqueness_ratio: 120}\n",
       "matcher.uniqueness_ratio"},
      {"p2 not above p1", SceneYaml() + "matcher: {algorithm: sgbm, p1: 500, p2: 400}\n",
       "matcher.p2"},
      {"sgbm key with bm", SceneYaml() + "matcher: {p1: 100}\n", "matcher.p1"},
      {"bm key with sgbm", SceneYaml() + "matcher: {algorithm: sgbm, texture_threshold: 5}\n",
       "matcher.texture_threshold"},
      {"bad algorithm", SceneYaml() + "matcher: {algorithm: census}\n", "matcher.algorithm"},
      {"scene with calibration", SceneYaml() + "calibration: {format: opencv, file: x.yaml}\n",
       "calibration"},
      {"scene with camera", SceneYaml() + kRectifiedCamera, "camera"},
      {"scene without file or inline scene", "source: {type: scene, scene: {mode: stereo_pair}}\n",
       "source.scene.file"},
      {"missing scene file", "source: {type: scene, scene: {file: /nonexistent/scene.yaml}}\n",
       "source.scene.file"},
      {"bad scene mode", SceneYaml("    mode: lidar\n"), "source.scene.mode"},
      {"section of another type", SceneYaml() + "  video: {device: 0}\n", "source.video"},
      {"files without camera", files + pair, "camera"},
      {"files with camera and calibration",
       files + pair + kRectifiedCamera + "calibration: {format: opencv, file: x.yaml}\n", "camera"},
      {"pattern and list", files + pair + "    left_files: a/*.png\n" + kRectifiedCamera,
       "source.files.left_pattern"},
      {"pattern without field",
       files + "    left_pattern: left.png\n    right_pattern: r_%d.png\n" + kRectifiedCamera,
       "source.files.left_pattern"},
      {"negative start index", files + pair + "    start_index: -1\n" + kRectifiedCamera,
       "source.files.start_index"},
      {"negative focal length",
       files + pair +
           "camera: {focal_px: -4, baseline_m: 0.12, cx_px: 1, cy_px: 1, width: 8, height: 8}\n",
       "camera.focal_px"},
      {"missing calibration file",
       files + pair + "calibration: {format: opencv, file: /nonexistent/stereo.yaml}\n",
       "calibration.file"},
      {"bad calibration format", files + pair + "calibration: {format: kalibr, file: x}\n",
       "calibration.format"},
      {"odd side-by-side width",
       "source: {type: video, video: {layout: side_by_side, device: 0, width: 1279}}\n" +
           std::string(kRectifiedCamera),
       "source.video.width"},
      {"same device twice",
       "source: {type: video, video: {left_device: 0, right_device: 0}}\n" +
           std::string(kRectifiedCamera),
       "source.video.right_device"},
      {"replay with calibration",
       "source: {type: replay, replay: {files: d/*.pfm}}\n"
       "calibration: {format: opencv, file: x.yaml}\n",
       "calibration"},
      {"replay with matcher",
       "source: {type: replay, replay: {files: d/*.pfm}}\n" + std::string(kRectifiedCamera) +
           "matcher: {block_size: 9}\n",
       "matcher"},
      {"bad replay format",
       "source: {type: replay, replay: {files: d/*.pfm, format: tiff}}\n" +
           std::string(kRectifiedCamera),
       "source.replay.format"},
  };
  for (const BadCase& c : cases) {
    const std::string message = LoadError(c.yaml);
    EXPECT_NE(message, "") << c.what;
    EXPECT_NE(message.find(c.key), std::string::npos)
        << c.what << ": expected '" << c.key << "' in: " << message;
    EXPECT_NE(message.find("camera.yaml"), std::string::npos) << c.what << ": " << message;
  }
}

TEST(CameraOptionsTest, ReadsImageSizeLimits) {
  const std::string files =
      "source:\n  type: files\n  files:\n    left_files: l/*.png\n    right_files: r/*.png\n";
  const std::string replay = "source:\n  type: replay\n  replay:\n    files: d/*.pfm\n";
  {
    const auto o = CreateCameraOptions(config::Dictionary::LoadString(files + kRectifiedCamera));
    EXPECT_EQ(o.files.max_image.max_width_px, 8192);
    EXPECT_EQ(o.files.max_image.max_height_px, 8192);
  }
  {
    const auto o = CreateCameraOptions(config::Dictionary::LoadString(
        files + "    max_image_width: 16384\n    max_image_height: 1\n" + kRectifiedCamera));
    EXPECT_EQ(o.files.max_image.max_width_px, 16384);
    EXPECT_EQ(o.files.max_image.max_height_px, 1);
  }
  {
    const auto o = CreateCameraOptions(config::Dictionary::LoadString(
        replay + "    max_image_width: 1\n    max_image_height: 16384\n" + kRectifiedCamera));
    EXPECT_EQ(o.replay.max_image.max_width_px, 1);
    EXPECT_EQ(o.replay.max_image.max_height_px, 16384);
  }
  const std::vector<BadCase> cases = {
      {"zero width", files + "    max_image_width: 0\n" + kRectifiedCamera,
       "source.files.max_image_width"},
      {"width above 16384", files + "    max_image_width: 16385\n" + kRectifiedCamera,
       "source.files.max_image_width"},
      {"height above 16384", replay + "    max_image_height: 16385\n" + kRectifiedCamera,
       "source.replay.max_image_height"},
      {"height not a number", replay + "    max_image_height: big\n" + kRectifiedCamera,
       "source.replay.max_image_height"},
      {"limit for the video source",
       "source: {type: video, video: {left_device: 0, right_device: 1, max_image_width: 100}}\n" +
           std::string(kRectifiedCamera),
       "source.video.max_image_width"},
  };
  for (const BadCase& c : cases) {
    const std::string message = LoadError(c.yaml);
    EXPECT_NE(message.find(c.key), std::string::npos)
        << c.what << ": expected '" << c.key << "' in: " << message;
  }
}

}  // namespace
}  // namespace xhmap::stereo
