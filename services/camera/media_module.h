#ifndef XHMAP_CAMERA_MEDIA_MODULE_H_
#define XHMAP_CAMERA_MEDIA_MODULE_H_

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "services/camera/stereo/media_sources.h"

// The camera's media module: the file and device sources
// (stereo::LinkedMediaSources() of xhmap_stereo_media) in a shared object of
// their own, xhmap_camera_media, that xhmap-camera loads only when its
// configuration selects image files, video devices or disparity replay. The
// synthetic scene then runs without OpenCV's imgcodecs and videoio and the
// libraries they pull in.

namespace xhmap::camera {

// What the program and a module must agree on before one calls the other.
// The sizes catch a module left over from a build with other option structs.
struct MediaModuleAbi {
  std::uint32_t version;
  std::uint32_t image_pair_options_size;  // [bytes]
  std::uint32_t video_options_size;       // [bytes]
  std::uint32_t replay_options_size;      // [bytes]
  std::uint32_t stereo_frame_size;        // [bytes]

  bool operator==(const MediaModuleAbi& o) const {
    return version == o.version && image_pair_options_size == o.image_pair_options_size &&
           video_options_size == o.video_options_size &&
           replay_options_size == o.replay_options_size && stereo_frame_size == o.stereo_frame_size;
  }
};

inline constexpr MediaModuleAbi kMediaModuleAbi{
    1, sizeof(stereo::ImagePairSourceOptions), sizeof(stereo::VideoSourceOptions),
    sizeof(stereo::DisparityReplayOptions), sizeof(stereo::StereoFrame)};

// The symbol the module exports, of type MediaModuleEntry: its sources, or
// null when 'abi' is not the one it was built with.
inline constexpr char kMediaModuleEntryName[] = "xhmap_camera_media_sources";
extern "C" {
using MediaModuleEntry = const stereo::MediaSources* (*)(const MediaModuleAbi* abi);
}

// The module cannot be found, loaded or used; the message names the file(s)
// and the reason.
class MediaModuleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where the module is looked for, in order: the folder of the running
// executable (the build tree), then the install layout's module folder
// relative to it (bin/ -> lib/xhmap/).
std::vector<std::string> MediaModuleCandidates();

// Loads the module from the first candidate that exists, once per process
// (later calls return the same sources; the module is never unloaded).
// Throws MediaModuleError listing the candidates when none exists, or with
// the loader's reason when the file exists but cannot be loaded or used.
const stereo::MediaSources& LoadMediaModule();

// Loads the module from 'path'. Throws MediaModuleError as above.
const stereo::MediaSources& LoadMediaModule(const std::string& path);

}  // namespace xhmap::camera

#endif  // XHMAP_CAMERA_MEDIA_MODULE_H_
