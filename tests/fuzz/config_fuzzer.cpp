// YAML text through the configuration reader and every program's option
// loader, each on its own parse of the text as the programs read their
// files: the three services (dds: section, their own section, top-level
// keys, unknown keys refused), the pipeline file, the floor calibration
// file and scene files. The documented failure is config::ConfigError;
// anything else escaping is a finding.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "services/camera/camera_service_options.h"
#include "services/camera/scene/scene_options.h"
#include "services/camera/stereo/camera_options.h"
#include "services/common/config/dictionary.h"
#include "services/common/service/service_options.h"
#include "services/obstacle/obstacle_options.h"
#include "services/obstacle/xh/xh_options.h"
#include "services/tilt/core/tilt_options.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using xhmap::config::Dictionary;

// The text is read as if it were a file in config/, so relative paths in it
// (pipeline_file, calibration_file, scene files) find the shipped files.
const std::string kConfigDir = XHMAP_CONFIG_DIR;
const std::string kSource = kConfigDir + "/fuzz.yaml";

// Loads 'yaml' afresh and runs 'load' on it; ConfigError is an accepted
// outcome.
void Try(const std::string& yaml, const std::function<void(const Dictionary&)>& load) {
  try {
    const Dictionary root = Dictionary::LoadString(yaml, kSource);
    load(root);
  } catch (const xhmap::config::ConfigError&) {
  }
}

// A service file: what ServiceMain reads before and after the service's
// own loader.
void ServiceFile(const std::string& yaml, const std::function<void(const Dictionary&)>& own) {
  Try(yaml, [&own](const Dictionary& root) {
    if (const auto dds = root.GetOptionalDictionary("dds")) {
      xhmap::service::CreateDdsOptions(*dds);
    }
    own(root);
    root.CheckAllKeysUsed();
  });
}

// Paths the loaders would open that are not files: reading them blocks or
// never ends, which says nothing about the code under test.
bool NamesDevice(const std::string& text) {
  for (const char* prefix : {"/dev/", "/proc/", "/sys/"}) {
    if (text.find(prefix) != std::string::npos) return true;
  }
  return false;
}

// Whether 'yaml' mentions the key a loader asks for first. A loader whose
// first key is missing only throws; the parse before it is already covered
// by the dds-only load every input gets, and each loader costs another parse.
bool Mentions(const std::string& yaml, const char* key) {
  return yaml.find(key) != std::string::npos;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  if (NamesDevice(yaml)) return 0;

  // What every service reads: the dds: section and no unknown key.
  ServiceFile(yaml, [](const Dictionary&) {});
  // xhmap-camera (camera_main.cpp).
  if (Mentions(yaml, "camera")) {
    ServiceFile(yaml, [](const Dictionary& root) {
      xhmap::camera::CreateCameraServiceOptions(
          root, xhmap::stereo::CreateCameraOptions(root.GetDictionary("camera")));
    });
  }
  // xhmap-tilt (tilt_main.cpp).
  if (Mentions(yaml, "tilt")) {
    ServiceFile(yaml, [](const Dictionary& root) {
      xhmap::tilt::CreateTiltOptions(root.GetDictionary("tilt"));
    });
  }
  // xhmap-obstacles (obstacle_main.cpp).
  if (Mentions(yaml, "obstacle")) {
    ServiceFile(yaml, [](const Dictionary& root) {
      xhmap::obstacle::CreateObstacleServiceOptions(root.GetDictionary("obstacle"), kConfigDir);
    });
  }
  // The pipeline file the obstacle section names (as LoadPipelineOptions;
  // camera comes first, then xh_map).
  if (Mentions(yaml, "xh_map")) {
    Try(yaml, [](const Dictionary& root) {
      xhmap::xh::CreatePipelineOptions(root);
      root.CheckAllKeysUsed();
    });
  }
  // Scene files of xhmap-scene and the camera's scene source (as
  // LoadSceneFile; camera, then mounting).
  if (Mentions(yaml, "mounting")) {
    Try(yaml, [](const Dictionary& root) {
      xhmap::scene::CreateSceneOptions(root);
      root.CheckAllKeysUsed();
    });
  }
  // A floor calibration file, which is only read from a path (floor_band
  // first).
  if (Mentions(yaml, "floor_band")) {
    static xhmap::fuzz::ScratchFile file(".yaml");
    try {
      xhmap::xh::LoadFloorCalibration(file.Write(data, size));
    } catch (const xhmap::config::ConfigError&) {
    }
  }
  return 0;
}
