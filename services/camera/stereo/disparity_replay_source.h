#ifndef XHMAP_STEREO_DISPARITY_REPLAY_SOURCE_H_
#define XHMAP_STEREO_DISPARITY_REPLAY_SOURCE_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "services/camera/stereo/file_sequence.h"
#include "services/camera/stereo/frame_source.h"
#include "services/camera/stereo/media_source_options.h"
#include "services/common/disparity_io/disparity_format.h"

namespace xhmap::stereo {

// The format a file is read as: 'format' itself unless kAuto, else by the
// file (.pfm -> kPfm, 8-bit image -> kPlain8, 16-bit image -> kKitti16), from
// its header alone. Throws SourceError for an unreadable file or a header
// that is garbled or beyond 'limit'.
io::DisparityFormat ResolveDisparityFormat(const std::string& path, io::DisparityFormat format,
                                           const io::ImageSizeLimit& limit = {});

// Replays recorded disparity maps (CV_32FC1 [px], 0 = no match) through
// services/common/disparity_io. Frames carry no images.
class DisparityReplaySource : public FrameSource {
 public:
  // Throws std::invalid_argument for bad options and SourceError when the
  // first file is missing, unreadable or larger than options.max_image.
  explicit DisparityReplaySource(const DisparityReplayOptions& options);

  bool Next(StereoFrame* frame) override;
  std::string Describe() const override;

  // 1 for 8-bit files, 1/256 for KITTI, scale16 for plain 16-bit, 1/16 for
  // PFM (continuous values).
  double disparity_step_px() const override;

 private:
  DisparityReplayOptions options_;
  FileSequence files_;
  io::DisparityFormat resolved_format_;
  std::size_t position_ = 0;
  std::int64_t index_ = 0;
  cv::Size size_;
};

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_DISPARITY_REPLAY_SOURCE_H_
