#ifndef XHMAP_IO_DISPARITY_FORMAT_H_
#define XHMAP_IO_DISPARITY_FORMAT_H_

#include <string>

namespace xhmap::io {

// How a disparity file stores its values. Kept apart from the readers and
// writers (disparity_io.h) so that options can name a format without linking
// OpenCV's image codecs.
enum class DisparityFormat {
  kAuto,     // by extension and depth: .pfm -> kPfm, 8-bit -> kPlain8, 16-bit -> kKitti16
  kPlain8,   // 8-bit PNG/PGM, value = disparity [px] (Bumblebee-style), 0 = no match
  kPlain16,  // 16-bit PNG, disparity [px] = value * scale16, 0 = no match
  kKitti16,  // 16-bit PNG, value = disparity * 256 [px], 0 = no match (KITTI)
  kPfm,      // little- or big-endian float PFM; NaN/Inf/negative -> 0
};

// Parses a format name used on command lines and in config files:
// "auto", "plain8", "plain16", "kitti", "pfm". Throws std::invalid_argument.
DisparityFormat ParseDisparityFormat(const std::string& name);

}  // namespace xhmap::io

#endif  // XHMAP_IO_DISPARITY_FORMAT_H_
