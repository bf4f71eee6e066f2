// Every file shipped in config/ must load with the loader of the program
// that reads it; a file nobody can load, or a new file without a loader
// here, fails. A table of broken files checks that the error names the key
// path and the offending value.
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/camera/camera_service_options.h"
#include "services/camera/scene/scene_options.h"
#include "services/camera/stereo/camera_options.h"
#include "services/camera/stereo/rectifier.h"
#include "services/common/config/dictionary.h"
#include "services/common/service/service_options.h"
#include "services/common/testing/temp_dir.h"
#include "services/obstacle/evaluation/evaluation_options.h"
#include "services/obstacle/obstacle_options.h"
#include "services/obstacle/xh/xh_options.h"
#include "services/tilt/core/tilt_options.h"

namespace xhmap {
namespace {

namespace fs = std::filesystem;
using Loader = std::function<void(const std::string& path)>;

std::string ConfigDir() { return std::string(XHMAP_CONFIG_DIR); }

using TopLevelKeys = std::function<void(const config::Dictionary& root)>;

// A service file: a dds: section, the service's own section and, when
// 'top_level' is given, the service's own keys at the top level.
template <typename F>
Loader ServiceFile(const std::string& section, F create, TopLevelKeys top_level = {}) {
  return [section, create, top_level](const std::string& path) {
    const auto d = config::Dictionary::LoadFile(path);
    if (const auto dds = d.GetOptionalDictionary("dds")) service::CreateDdsOptions(*dds);
    if (top_level) top_level(d);
    create(d.GetDictionary(section));
    d.CheckAllKeysUsed();
  };
}

// The camera section: relative paths inside it resolve from the folder of the
// file, as they do in a file of camera options alone.
Loader CameraServiceFile() {
  return ServiceFile(
      "camera", [](const config::Dictionary& d) { stereo::CreateCameraOptions(d); },
      [](const config::Dictionary& root) {
        camera::CreateCameraServiceOptions(
            root, stereo::CreateCameraOptions(root.GetDictionary("camera")));
      });
}

// Which loader reads which shipped file, by path relative to config/.
Loader LoaderFor(const std::string& relative) {
  if (relative.rfind("scenes/", 0) == 0) {
    return [](const std::string& path) { scene::LoadSceneFile(path); };
  }
  // OpenCV FileStorage files (%YAML:1.0), read by the camera's rectifier.
  if (relative.rfind("calibration/", 0) == 0) {
    return [](const std::string& path) { stereo::LoadOpenCvStereoCalibration(path); };
  }
  static const std::map<std::string, Loader> kLoaders = {
      {"tilt.yaml",
       ServiceFile("tilt", [](const config::Dictionary& d) { tilt::CreateTiltOptions(d); })},
      {"camera.yaml", CameraServiceFile()},
      {"camera_files.yaml", CameraServiceFile()},
      {"obstacle.yaml", ServiceFile("obstacle",
                                    [](const config::Dictionary& d) {
                                      obstacle::CreateObstacleServiceOptions(d, ConfigDir());
                                    })},
      {"pipeline.yaml", [](const std::string& path) { xh::LoadPipelineOptions(path); }},
      {"floor_calibration.yaml", [](const std::string& path) { xh::LoadFloorCalibration(path); }},
      // The KITTI preset: xhmap-match and the camera service, xhmap-evaluate.
      {"kitti/camera.yaml", CameraServiceFile()},
      {"kitti/pipeline.yaml", [](const std::string& path) { xh::LoadPipelineOptions(path); }},
      {"kitti/evaluation.yaml",
       [](const std::string& path) { evaluation::LoadEvaluationOptions(path); }},
  };
  // The paper preset: the same programs, paths from config/paper/.
  static const std::map<std::string, Loader> kPaperLoaders = {
      {"paper/tilt.yaml", kLoaders.at("tilt.yaml")},
      {"paper/camera.yaml", CameraServiceFile()},
      {"paper/obstacle.yaml", ServiceFile("obstacle",
                                          [](const config::Dictionary& d) {
                                            obstacle::CreateObstacleServiceOptions(
                                                d, ConfigDir() + "/paper");
                                          })},
      {"paper/pipeline.yaml", kLoaders.at("pipeline.yaml")},
  };
  if (const auto paper = kPaperLoaders.find(relative); paper != kPaperLoaders.end()) {
    return paper->second;
  }
  const auto it = kLoaders.find(relative);
  return it == kLoaders.end() ? Loader() : it->second;
}

std::vector<std::string> ShippedFiles() {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(ConfigDir())) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") {
      files.push_back(fs::relative(e.path(), ConfigDir()).string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

class ShippedConfigTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedConfigTest, Loads) {
  const Loader load = LoaderFor(GetParam());
  ASSERT_TRUE(load) << "no loader knows config/" << GetParam() << "; add it to LoaderFor";
  EXPECT_NO_THROW(load(ConfigDir() + "/" + GetParam())) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(AllFiles, ShippedConfigTest, ::testing::ValuesIn(ShippedFiles()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

TEST(ShippedConfigTest, FindsTheFiles) { EXPECT_GE(ShippedFiles().size(), 6u); }

struct BadFile {
  const char* name;
  const char* loader;  // a key of LoaderFor
  const char* text;
  const char* expected;  // must appear in the error message
};

// Names the case in test output instead of dumping its bytes.
void PrintTo(const BadFile& bad, std::ostream* os) { *os << bad.name; }

class BadConfigTest : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadConfigTest, FailsNamingKeyAndValue) {
  const BadFile& bad = GetParam();
  const testing::TempDir dir("bad_config");
  const fs::path path = dir.path() / (std::string(bad.name) + ".yaml");
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(bad.text, f);
    std::fclose(f);
  }
  try {
    LoaderFor(bad.loader)(path.string());
    ADD_FAILURE() << bad.name << ": accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(bad.expected), std::string::npos)
        << bad.name << ": message was: " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadConfigTest,
    ::testing::Values(
        BadFile{"unknown_top_key", "tilt.yaml",
                "tilt: {rate_hz: 50, source: simulated, simulated: {}}\nextra: 1\n",
                "extra: unknown key"},
        BadFile{
            "bad_transport", "tilt.yaml",
            "dds: {transport: ethernet}\ntilt: {rate_hz: 50, source: simulated, simulated: {}}\n",
            "dds.transport: got 'ethernet', expected one of"},
        BadFile{"bad_domain", "tilt.yaml",
                "dds: {domain_id: 999}\ntilt: {rate_hz: 50, source: simulated, simulated: {}}\n",
                "dds.domain_id: got 999"},
        BadFile{"rate_not_number", "tilt.yaml", "tilt: {rate_hz: fast, source: simulated}\n",
                "tilt.rate_hz: got 'fast'"},
        BadFile{"missing_section", "tilt.yaml", "dds: {}\n", "tilt: missing"},
        BadFile{"not_yaml", "tilt.yaml", "tilt: [1, 2\n", "not valid YAML"},
        BadFile{"scene_unknown_key", "scenes/x.yaml",
                "camera: {focal_px: 486, baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5, width: "
                "640, height: 480}\nmounting: {height_m: 0.6}\nboxes:\n  - {center_m: [2, 0], "
                "size_m: [0.4, 0.4, 0.6], colour: red}\n",
                "boxes[0].colour"},
        BadFile{"camera_bad_rate", "camera.yaml",
                "camera: {rate_hz: -15, source: {type: scene, scene: {file: none.yaml}}}\n",
                "camera.rate_hz: got -15"},
        BadFile{"camera_missing_scene_file", "camera.yaml",
                "camera: {source: {type: scene, scene: {file: none.yaml}}}\n",
                "camera.source.scene.file"},
        BadFile{"camera_bad_left_image", "camera.yaml",
                "camera: {source: {type: scene, scene: {scene: {camera: {focal_px: 486, "
                "baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5, width: 640, height: 480}, "
                "mounting: {height_m: 0.6}}}}}\npublish_left_image: maybe\n",
                "publish_left_image: got 'maybe'"},
        BadFile{"camera_empty_frame_id", "camera.yaml",
                "camera: {source: {type: scene, scene: {scene: {camera: {focal_px: 486, "
                "baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5, width: 640, height: 480}, "
                "mounting: {height_m: 0.6}}}}}\nframes: {optical: ''}\n",
                "frames.optical: got '', expected a non-empty frame id"},
        BadFile{"camera_mounting_with_scene", "camera.yaml",
                "camera: {source: {type: scene, scene: {scene: {camera: {focal_px: 486, "
                "baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5, width: 640, height: 480}, "
                "mounting: {height_m: 0.6}}}}}\nmounting: {height_m: 0.6}\n",
                "mounting: not with a scene source"},
        BadFile{"camera_unknown_top_key", "camera.yaml",
                "camera: {source: {type: scene, scene: {scene: {camera: {focal_px: 486, "
                "baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5, width: 640, height: 480}, "
                "mounting: {height_m: 0.6}}}}}\npublish_left_images: true\n",
                "publish_left_images: unknown key"},
        BadFile{"obstacle_empty_frame", "obstacle.yaml",
                "obstacle: {frame_id: '', pipeline_file: pipeline.yaml}\n",
                "obstacle.frame_id: got '', expected a non-empty frame id"},
        BadFile{"obstacle_missing_pipeline", "obstacle.yaml",
                "obstacle: {pipeline_file: nowhere.yaml}\n", "nowhere.yaml: cannot be read"},
        BadFile{"obstacle_bad_timeout", "obstacle.yaml",
                "obstacle: {tilt_timeout_s: -1, pipeline_file: pipeline.yaml}\n",
                "obstacle.tilt_timeout_s: got -1"},
        BadFile{"scene_negative_focal", "scenes/x.yaml",
                "camera: {focal_px: -486, baseline_m: 0.12, cx_px: 319.5, cy_px: 239.5, width: "
                "640, height: 480}\nmounting: {height_m: 0.6}\n",
                "camera.focal_px: got -486"}),
    [](const ::testing::TestParamInfo<BadFile>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace xhmap
