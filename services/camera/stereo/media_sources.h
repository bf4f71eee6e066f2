#ifndef XHMAP_STEREO_MEDIA_SOURCES_H_
#define XHMAP_STEREO_MEDIA_SOURCES_H_

#include <memory>

#include "services/camera/stereo/frame_source.h"
#include "services/camera/stereo/media_source_options.h"

namespace xhmap::stereo {

// Opens the sources that read image files, video devices and disparity files.
// Their code needs OpenCV's imgcodecs and videoio, which bring dozens of
// codec, container and GIS libraries with them, so it lives in its own
// library (xhmap_stereo_media): linked in through LinkedMediaSources()
// (linked_media_sources.h), or loaded at run time by a program that wants
// none of it unless a configuration asks for such a source. Each function
// throws what the source's constructor throws: std::invalid_argument for bad
// options, SourceError for a device or file that cannot be opened.
struct MediaSources {
  std::unique_ptr<FrameSource> (*open_image_pairs)(const ImagePairSourceOptions& options);
  std::unique_ptr<FrameSource> (*open_video)(const VideoSourceOptions& options);
  std::unique_ptr<FrameSource> (*open_disparity_replay)(const DisparityReplayOptions& options);
};

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_MEDIA_SOURCES_H_
