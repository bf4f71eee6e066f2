#include "services/camera/stereo/linked_media_sources.h"

#include "services/camera/stereo/disparity_replay_source.h"
#include "services/camera/stereo/image_pair_source.h"
#include "services/camera/stereo/video_source.h"

namespace xhmap::stereo {
namespace {

std::unique_ptr<FrameSource> OpenImagePairs(const ImagePairSourceOptions& options) {
  return std::make_unique<ImagePairSource>(options);
}

std::unique_ptr<FrameSource> OpenVideo(const VideoSourceOptions& options) {
  return std::make_unique<VideoSource>(options);
}

std::unique_ptr<FrameSource> OpenDisparityReplay(const DisparityReplayOptions& options) {
  return std::make_unique<DisparityReplaySource>(options);
}

}  // namespace

const MediaSources& LinkedMediaSources() {
  static const MediaSources sources{&OpenImagePairs, &OpenVideo, &OpenDisparityReplay};
  return sources;
}

}  // namespace xhmap::stereo
