#include "services/camera/stereo/media_source_options.h"

#include <cmath>
#include <stdexcept>

namespace xhmap::stereo {
namespace {

std::optional<OptionProblem> FindSpecProblem(const std::string& key, const FileSequenceSpec& s) {
  if (s.pattern.empty() == s.files.empty()) {
    return OptionProblem{key, "give either a pattern or a list of files, not both or neither"};
  }
  if (s.start_index < 0) {
    return OptionProblem{key + ".start_index",
                         "got " + std::to_string(s.start_index) + ", expected >= 0"};
  }
  if (!s.pattern.empty()) {
    try {
      NumberedPattern pattern(s.pattern);
    } catch (const std::invalid_argument& e) {
      return OptionProblem{key + ".pattern", e.what()};
    }
  }
  return std::nullopt;
}

std::optional<OptionProblem> FindLimitProblem(const io::ImageSizeLimit& limit) {
  if (limit.max_width_px < 1) {
    return OptionProblem{"max_image_width",
                         "got " + std::to_string(limit.max_width_px) + ", expected >= 1"};
  }
  if (limit.max_height_px < 1) {
    return OptionProblem{"max_image_height",
                         "got " + std::to_string(limit.max_height_px) + ", expected >= 1"};
  }
  return std::nullopt;
}

}  // namespace

std::optional<OptionProblem> FindImagePairSourceOptionsProblem(const ImagePairSourceOptions& o) {
  if (!(o.rate_hz > 0.0) || !std::isfinite(o.rate_hz)) {
    return OptionProblem{"rate_hz", "got " + std::to_string(o.rate_hz) + ", expected > 0"};
  }
  if (auto p = FindSpecProblem("left", o.left)) return p;
  if (auto p = FindSpecProblem("right", o.right)) return p;
  if (o.left.pattern.empty() != o.right.pattern.empty()) {
    return OptionProblem{"right", "left and right must both be patterns or both be lists"};
  }
  return FindLimitProblem(o.max_image);
}

std::optional<OptionProblem> FindVideoSourceOptionsProblem(const VideoSourceOptions& o) {
  if (o.left_device.empty()) return OptionProblem{"left_device", "must not be empty"};
  if (o.layout == VideoLayout::kTwoDevices) {
    if (o.right_device.empty()) return OptionProblem{"right_device", "must not be empty"};
    if (o.right_device == o.left_device) {
      return OptionProblem{"right_device", "is the same device as left_device"};
    }
  }
  if (o.width < 0)
    return OptionProblem{"width", "got " + std::to_string(o.width) + ", expected >= 0"};
  if (o.height < 0) {
    return OptionProblem{"height", "got " + std::to_string(o.height) + ", expected >= 0"};
  }
  if (o.layout == VideoLayout::kSideBySide && o.width % 2 != 0) {
    return OptionProblem{
        "width", "got " + std::to_string(o.width) + ", a side-by-side frame needs an even width"};
  }
  if (!(o.fps >= 0.0) || !std::isfinite(o.fps)) {
    return OptionProblem{"fps", "got " + std::to_string(o.fps) + ", expected >= 0"};
  }
  return std::nullopt;
}

std::optional<OptionProblem> FindDisparityReplayOptionsProblem(const DisparityReplayOptions& o) {
  if (o.files.pattern.empty() == o.files.files.empty()) {
    return OptionProblem{"files", "give either a pattern or a list of files, not both or neither"};
  }
  if (o.files.start_index < 0) {
    return OptionProblem{"start_index",
                         "got " + std::to_string(o.files.start_index) + ", expected >= 0"};
  }
  if (!o.files.pattern.empty()) {
    try {
      NumberedPattern pattern(o.files.pattern);
    } catch (const std::invalid_argument& e) {
      return OptionProblem{"pattern", e.what()};
    }
  }
  if (!(o.scale16 > 0.0) || !std::isfinite(o.scale16)) {
    return OptionProblem{"scale16", "got " + std::to_string(o.scale16) + ", expected > 0"};
  }
  if (!(o.rate_hz > 0.0) || !std::isfinite(o.rate_hz)) {
    return OptionProblem{"rate_hz", "got " + std::to_string(o.rate_hz) + ", expected > 0"};
  }
  return FindLimitProblem(o.max_image);
}

}  // namespace xhmap::stereo
