#ifndef XHMAP_STEREO_LINKED_MEDIA_SOURCES_H_
#define XHMAP_STEREO_LINKED_MEDIA_SOURCES_H_

#include "services/camera/stereo/media_sources.h"

namespace xhmap::stereo {

// The image-file, video and disparity-replay sources of this library
// (ImagePairSource, VideoSource, DisparityReplaySource), for programs that
// link target xhmap_stereo_media.
const MediaSources& LinkedMediaSources();

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_LINKED_MEDIA_SOURCES_H_
