#ifndef XHMAP_STEREO_MEDIA_SOURCE_OPTIONS_H_
#define XHMAP_STEREO_MEDIA_SOURCE_OPTIONS_H_

#include <optional>
#include <string>

#include "services/camera/stereo/file_sequence.h"
#include "services/camera/stereo/option_problem.h"
#include "services/common/disparity_io/disparity_format.h"
#include "services/common/disparity_io/image_header.h"

namespace xhmap::stereo {

// Options of the sources that read image files, video devices and disparity
// files, and their checks. The sources themselves (image_pair_source.h,
// video_source.h, disparity_replay_source.h) need OpenCV's imgcodecs and
// videoio; these declarations do not, so the core and the configuration
// reader check them without loading either.

struct ImagePairSourceOptions {
  FileSequenceSpec left;   // e.g. pattern "left_%06d.png"
  FileSequenceSpec right;  // e.g. pattern "right_%06d.png"
  double rate_hz = 15.0;   // [Hz] frame i has time_s = i / rate_hz
  bool loop = false;       // start again after the last pair
  // Larger images are refused from their header, before decoding.
  io::ImageSizeLimit max_image;
};

// Keys: "rate_hz" (must be positive), "left" / "right" (a spec needs exactly
// one of pattern and files), "start_index", "max_image_width" and
// "max_image_height" (positive).
std::optional<OptionProblem> FindImagePairSourceOptionsProblem(const ImagePairSourceOptions& o);

enum class VideoLayout {
  kTwoDevices,  // one device per camera
  kSideBySide,  // one device whose frames hold left | right
};

struct VideoSourceOptions {
  VideoLayout layout = VideoLayout::kTwoDevices;
  // A device index ("0") or anything cv::VideoCapture opens by name (a
  // /dev/video path, a video file, a URL).
  std::string left_device = "0";
  std::string right_device = "1";  // two devices only
  int width = 0;                   // [px] capture width asked of each device; 0 = its default
  int height = 0;                  // [px] capture height; 0 = its default
  double fps = 0.0;                // [Hz] frame rate asked of each device; 0 = its default
  bool loop = false;               // video files: start again at the end
};

// Keys: "left_device", "right_device" (not empty), "width", "height", "fps"
// (>= 0); a side-by-side width must be even.
std::optional<OptionProblem> FindVideoSourceOptionsProblem(const VideoSourceOptions& o);

struct DisparityReplayOptions {
  FileSequenceSpec files;  // e.g. pattern "disp_%06d.pfm" or files ["kitti/*_10.png"]
  io::DisparityFormat format = io::DisparityFormat::kAuto;
  double scale16 = 1.0 / 256.0;  // [px per count] of plain 16-bit files
  double rate_hz = 15.0;         // [Hz] frame i has time_s = i / rate_hz
  bool loop = false;             // start again after the last file
  // Larger disparity maps are refused from their header, before decoding.
  io::ImageSizeLimit max_image;
};

// Keys: "files" (exactly one of pattern and list), "start_index",
// "scale16" and "rate_hz", "max_image_width" and "max_image_height"
// (positive).
std::optional<OptionProblem> FindDisparityReplayOptionsProblem(const DisparityReplayOptions& o);

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_MEDIA_SOURCE_OPTIONS_H_
