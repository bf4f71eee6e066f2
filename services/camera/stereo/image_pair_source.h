#ifndef XHMAP_STEREO_IMAGE_PAIR_SOURCE_H_
#define XHMAP_STEREO_IMAGE_PAIR_SOURCE_H_

#include <cstddef>
#include <string>

#include "services/camera/stereo/file_sequence.h"
#include "services/camera/stereo/frame_source.h"
#include "services/camera/stereo/media_source_options.h"

namespace xhmap::stereo {

// Stereo pairs from image files, read as 8-bit grey. Both sides of a pair
// must exist and have one size, the same for the whole sequence. Files must
// be PNG, PNM, PFM, JPEG or BMP: their header is checked against
// options.max_image before they are decoded (Next() throws SourceError).
class ImagePairSource : public FrameSource {
 public:
  // Throws std::invalid_argument for bad options and SourceError when the
  // lists differ in length, a glob matches nothing or the first pair is
  // missing.
  explicit ImagePairSource(const ImagePairSourceOptions& options);

  bool Next(StereoFrame* frame) override;
  std::string Describe() const override;

 private:
  ImagePairSourceOptions options_;
  FileSequence left_;
  FileSequence right_;
  std::size_t position_ = 0;  // next file of the sequences
  std::int64_t index_ = 0;    // next frame index
  cv::Size size_;
};

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_IMAGE_PAIR_SOURCE_H_
