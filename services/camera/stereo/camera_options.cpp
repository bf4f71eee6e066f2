#include "services/camera/stereo/camera_options.h"

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "services/camera/scene/scene_options.h"
#include "services/camera/stereo/camera_info_options.h"
#include "services/common/config/replay_option.h"

namespace xhmap::stereo {
namespace {

using config::ConfigError;
using config::Dictionary;
using config::Range;

constexpr int kMaxImageSidePx = 16384;

// Throws the problem as a ConfigError at 'd' (the section the keys are in).
void Raise(const Dictionary& d, const std::optional<OptionProblem>& problem) {
  if (problem) throw d.Error(problem->key, problem->problem);
}

// A section that belongs to another source type is an error, not silently
// ignored.
void RefuseOtherSections(const Dictionary& source, const std::string& type) {
  for (const char* section : {"scene", "files", "video", "replay", "mcap"}) {
    if (section != type && source.Has(section)) {
      throw source.Error(section, "given, but source.type is '" + type + "'");
    }
  }
}

geometry::StereoCamera CreateCamera(const Dictionary& d) {
  geometry::StereoCamera c;
  c.focal_px = d.GetDouble("focal_px", Range<double>{1e-3, 1e6});
  c.baseline_m = d.GetDouble("baseline_m", Range<double>{1e-6, 1e3});
  c.width = d.GetInt("width", Range<int>{1, kMaxImageSidePx});
  c.height = d.GetInt("height", Range<int>{1, kMaxImageSidePx});
  c.cx_px = d.GetDouble("cx_px", Range<double>{-1.0 * c.width, 2.0 * c.width});
  c.cy_px = d.GetDouble("cy_px", Range<double>{-1.0 * c.height, 2.0 * c.height});
  return c;
}

StereoCalibration CreateCalibration(const Dictionary& d) {
  const std::string format = d.GetChoice("format", {"opencv", "ros"});
  if (format == "opencv") {
    const std::string file = ResolvePath(d, d.GetString("file"));
    try {
      return LoadOpenCvStereoCalibration(file);
    } catch (const CalibrationError& e) {
      throw d.Error("file", e.what());
    }
  }
  const std::string left = ResolvePath(d, d.GetString("left"));
  const std::string right = ResolvePath(d, d.GetString("right"));
  try {
    return LoadRosStereoCalibration(left, right);
  } catch (const ConfigError& e) {
    throw d.Error("left", std::string("camera_info files: ") + e.what());
  }
}

// The largest image a file source decodes; bounded like the camera's size.
io::ImageSizeLimit ReadImageSizeLimit(const Dictionary& d) {
  io::ImageSizeLimit limit;
  limit.max_width_px =
      d.GetInt("max_image_width", limit.max_width_px, Range<int>{1, kMaxImageSidePx});
  limit.max_height_px =
      d.GetInt("max_image_height", limit.max_height_px, Range<int>{1, kMaxImageSidePx});
  return limit;
}

// A file list entry: one path or one glob, resolved against the file's folder.
std::vector<std::string> FileList(const Dictionary& d, const std::string& key) {
  return {ResolvePath(d, d.GetString(key))};
}

void ReadSceneSection(const Dictionary& d, CameraOptions* o) {
  const bool has_file = d.Has("file");
  const bool has_inline = d.Has("scene");
  if (has_file == has_inline) {
    throw d.Error("file", "give either a scene file ('file') or an inline scene ('scene')");
  }
  if (has_file) {
    const std::string path = ResolvePath(d, d.GetString("file"));
    try {
      o->scene = scene::LoadSceneFile(path);
    } catch (const ConfigError& e) {
      throw d.Error("file", e.what());
    }
  } else {
    o->scene = scene::CreateSceneOptions(d.GetDictionary("scene"));
  }
  SceneSourceOptions& s = o->scene_source;
  const std::string mode = d.GetChoice("mode", "stereo_pair", {"stereo_pair", "ground_truth"});
  s.mode = mode == "ground_truth" ? SceneSourceMode::kGroundTruth : SceneSourceMode::kStereoPair;
  s.num_frames = d.GetInt("num_frames", 0, Range<int>::AtLeast(0));
  s.start_time_s = d.GetDouble("start_time_s", 0.0, Range<double>{-1e6, 1e6});
}

void ReadFilesSection(const Dictionary& d, CameraOptions* o) {
  ImagePairSourceOptions& f = o->files;
  const bool patterns = d.Has("left_pattern") || d.Has("right_pattern");
  const bool lists = d.Has("left_files") || d.Has("right_files");
  if (patterns == lists) {
    throw d.Error("left_pattern",
                  "give either left_pattern + right_pattern (with start_index) or "
                  "left_files + right_files (paths or globs)");
  }
  if (patterns) {
    f.left.pattern = ResolvePath(d, d.GetString("left_pattern"));
    f.right.pattern = ResolvePath(d, d.GetString("right_pattern"));
    f.left.start_index = f.right.start_index = d.GetInt("start_index", 0, Range<int>::AtLeast(0));
    for (const auto* key : {"left_pattern", "right_pattern"}) {
      try {
        NumberedPattern pattern(d.GetString(key));
      } catch (const std::invalid_argument& e) {
        throw d.Error(key, e.what());
      }
    }
  } else {
    f.left.files = FileList(d, "left_files");
    f.right.files = FileList(d, "right_files");
  }
  f.max_image = ReadImageSizeLimit(d);
}

void ReadVideoSection(const Dictionary& d, CameraOptions* o) {
  VideoSourceOptions& v = o->video;
  const std::string layout = d.GetChoice("layout", "two_devices", {"two_devices", "side_by_side"});
  v.layout = layout == "side_by_side" ? VideoLayout::kSideBySide : VideoLayout::kTwoDevices;
  if (v.layout == VideoLayout::kSideBySide) {
    v.left_device = d.GetString("device");
    v.right_device.clear();
  } else {
    v.left_device = d.GetString("left_device");
    v.right_device = d.GetString("right_device");
  }
  v.width = d.GetInt("width", 0, Range<int>{0, kMaxImageSidePx});
  v.height = d.GetInt("height", 0, Range<int>{0, kMaxImageSidePx});
  v.fps = d.GetDouble("fps", 0.0, Range<double>{0.0, 1000.0});
  auto problem = FindVideoSourceOptionsProblem(v);
  if (problem && problem->key == "left_device" && v.layout == VideoLayout::kSideBySide) {
    problem->key = "device";
  }
  Raise(d, problem);
}

void ReadReplaySection(const Dictionary& d, CameraOptions* o) {
  DisparityReplayOptions& r = o->replay;
  if (d.Has("pattern") == d.Has("files")) {
    throw d.Error("pattern", "give either pattern (with start_index) or files (a path or glob)");
  }
  if (d.Has("pattern")) {
    r.files.pattern = ResolvePath(d, d.GetString("pattern"));
    r.files.start_index = d.GetInt("start_index", 0, Range<int>::AtLeast(0));
    try {
      NumberedPattern pattern(d.GetString("pattern"));
    } catch (const std::invalid_argument& e) {
      throw d.Error("pattern", e.what());
    }
  } else {
    r.files.files = FileList(d, "files");
  }
  const std::string format =
      d.GetChoice("format", "auto", {"auto", "plain8", "plain16", "kitti", "pfm"});
  r.format = io::ParseDisparityFormat(format);
  r.scale16 = d.GetDouble("scale16", 1.0 / 256.0, Range<double>{1e-9, 1e6});
  r.max_image = ReadImageSizeLimit(d);
}

}  // namespace

std::string ResolvePath(const Dictionary& d, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || path.empty()) return path;
  std::error_code error;
  const std::filesystem::path source(d.source());
  if (std::filesystem::is_regular_file(source, error)) {
    return (source.parent_path() / p).lexically_normal().string();
  }
  return path;
}

MatcherOptions CreateMatcherOptions(const Dictionary& d) {
  MatcherOptions m;
  const std::string algorithm = d.GetChoice("algorithm", "bm", {"bm", "sgbm"});
  m.algorithm =
      algorithm == "sgbm" ? MatcherAlgorithm::kSemiGlobal : MatcherAlgorithm::kBlockMatching;
  const bool bm = m.algorithm == MatcherAlgorithm::kBlockMatching;
  if (!bm) {
    m.block_size = 5;
    m.pre_filter_cap = 63;
  }
  m.min_disparity = d.GetInt("min_disparity", m.min_disparity, Range<int>{0, 4096});
  m.num_disparities = d.GetInt("num_disparities", m.num_disparities, Range<int>{16, 4096});
  m.block_size = d.GetInt("block_size", m.block_size, Range<int>{bm ? 5 : 1, 255});
  m.uniqueness_ratio = d.GetInt("uniqueness_ratio", m.uniqueness_ratio, Range<int>{0, 100});
  m.speckle_window_size =
      d.GetInt("speckle_window_size", m.speckle_window_size, Range<int>{0, 1 << 20});
  m.speckle_range_px = d.GetInt("speckle_range_px", m.speckle_range_px, Range<int>{0, 1024});
  m.disp12_max_diff_px = d.GetInt("disp12_max_diff_px", m.disp12_max_diff_px, Range<int>{-1, 4096});
  m.pre_filter_cap = d.GetInt("pre_filter_cap", m.pre_filter_cap, Range<int>{1, bm ? 63 : 1023});
  m.crop_to_valid_window = d.GetBool("crop_to_valid_window", m.crop_to_valid_window);
  const auto refuse = [&](const char* key, const char* algorithm_name) {
    if (d.Has(key)) {
      throw d.Error(key, std::string("is an option of ") + algorithm_name + " only");
    }
  };
  if (bm) {
    const std::string pre_filter =
        d.GetChoice("pre_filter_type", "xsobel", {"xsobel", "normalized_response"});
    m.pre_filter_type = pre_filter == "normalized_response" ? BmPreFilter::kNormalizedResponse
                                                            : BmPreFilter::kXSobel;
    m.pre_filter_size = d.GetInt("pre_filter_size", m.pre_filter_size, Range<int>{5, 255});
    m.texture_threshold =
        d.GetInt("texture_threshold", m.texture_threshold, Range<int>::AtLeast(0));
    for (const char* key : {"p1", "p2", "sgbm_mode"}) refuse(key, "sgbm");
  } else {
    m.p1 = d.GetInt("p1", 0, Range<int>::AtLeast(0));
    m.p2 = d.GetInt("p2", 0, Range<int>::AtLeast(0));
    const std::string mode = d.GetChoice("sgbm_mode", "sgbm", {"sgbm", "hh", "sgbm_3way", "hh4"});
    m.sgbm_mode = mode == "hh"          ? SgbmMode::kHh
                  : mode == "sgbm_3way" ? SgbmMode::kSgbm3Way
                  : mode == "hh4"       ? SgbmMode::kHh4
                                        : SgbmMode::kSgbm;
    for (const char* key : {"pre_filter_type", "pre_filter_size", "texture_threshold"}) {
      refuse(key, "bm");
    }
  }
  Raise(d, FindMatcherOptionsProblem(m));
  return m;
}

CameraOptions CreateCameraOptions(const Dictionary& d) {
  CameraOptions o;
  o.rate_hz = d.GetDouble("rate_hz", 15.0, Range<double>{1e-3, 1000.0});
  o.loop = d.GetBool("loop", true);

  const Dictionary source = d.GetDictionary("source");
  const std::string type = source.GetChoice("type", {"scene", "files", "video", "replay", "mcap"});
  RefuseOtherSections(source, type);
  const Dictionary section = source.GetDictionary(type);
  if (type == "scene") {
    o.source_type = SourceType::kScene;
    ReadSceneSection(section, &o);
  } else if (type == "files") {
    o.source_type = SourceType::kFiles;
    ReadFilesSection(section, &o);
  } else if (type == "video") {
    o.source_type = SourceType::kVideo;
    ReadVideoSection(section, &o);
  } else if (type == "replay") {
    o.source_type = SourceType::kReplay;
    ReadReplaySection(section, &o);
  } else {
    o.source_type = SourceType::kMcap;
    o.mcap = config::ReadReplayOptions(
        section, config::ReplaySource{"/stereo/disparity", "stereo_msgs/msg/DisparityImage", true});
    // The messages carry their geometry and were matched when recorded.
    for (const char* key : {"camera", "calibration", "matcher"}) {
      if (d.Has(key)) throw d.Error(key, "not used with source.type 'mcap' (recorded disparities)");
    }
    Raise(d, FindCameraOptionsProblem(o));
    return o;
  }

  const bool rectified_input = type != "scene";
  const bool can_rectify = type == "files" || type == "video";
  if (type == "scene") {
    for (const char* key : {"camera", "calibration"}) {
      if (d.Has(key)) {
        throw d.Error(key, "not used with source.type 'scene': the scene file defines the camera");
      }
    }
    o.pipeline.camera = o.scene.camera;
  } else if (d.Has("calibration")) {
    if (!can_rectify) {
      throw d.Error("calibration", "replayed disparities are already rectified; give 'camera'");
    }
    if (d.Has("camera")) {
      throw d.Error("camera", "give either camera (rectified input) or calibration (raw input)");
    }
    o.pipeline.calibration = CreateCalibration(d.GetDictionary("calibration"));
    o.pipeline.camera = RectifiedCamera(*o.pipeline.calibration);
  } else if (rectified_input) {
    if (!d.Has("camera")) {
      throw d.Error("camera", "missing (required for source.type '" + type +
                                  "' without a calibration): give the rectified geometry");
    }
    o.pipeline.camera = CreateCamera(d.GetDictionary("camera"));
  }

  const auto matcher = d.GetOptionalDictionary("matcher");
  o.pipeline.matcher = matcher ? CreateMatcherOptions(*matcher) : MatcherOptions{};
  if (type == "replay" && matcher) {
    throw d.Error("matcher", "not used with source.type 'replay' (no matching)");
  }
  if (type == "scene" && o.scene_source.mode == SceneSourceMode::kGroundTruth && matcher) {
    throw d.Error("matcher", "not used with source.scene.mode 'ground_truth' (no matching)");
  }
  Raise(d, FindCameraOptionsProblem(o));
  return o;
}

CameraOptions LoadCameraFile(const std::string& path) {
  const Dictionary d = Dictionary::LoadFile(path);
  CameraOptions o = CreateCameraOptions(d);
  d.CheckAllKeysUsed();
  return o;
}

}  // namespace xhmap::stereo
