#ifndef XHMAP_IO_DISPARITY_IO_H_
#define XHMAP_IO_DISPARITY_IO_H_

#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

#include "services/common/disparity_io/disparity_format.h"
#include "services/common/disparity_io/image_header.h"

namespace xhmap::io {

// A disparity file that cannot be read or written; the message names the file.
class DisparityIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a disparity file into CV_32FC1 [px]; 0 marks no match. PFM rows are
// stored bottom to top; either byte order (sign of the scale) is accepted.
// The header is checked first (image_header.h): a size beyond 'limit', a
// garbled header, a PFM or PGM shorter than its header says, or a file that
// is not PNG, PGM or PFM is refused before anything is allocated or decoded.
// Throws DisparityIoError (message starts with the path) for those, when the
// file is missing, malformed, or its bit depth does not fit the format.
cv::Mat ReadDisparity(const std::string& path, DisparityFormat format = DisparityFormat::kAuto,
                      double scale16 = 1.0 / 256.0, const ImageSizeLimit& limit = {});

// Writes CV_32FC1 disparities. kAuto picks by extension: .pfm -> kPfm,
// .png -> kKitti16, .pgm -> kPlain8 (rounded, clamped to 255). Integer formats
// round to the nearest step, clamp to the type, write NaN/Inf/non-positive as
// 0, and never turn a positive disparity into 0 (16-bit formats). PFM keeps
// the values as they are, in host byte order (the scale's sign says which).
// Throws DisparityIoError naming the file.
void WriteDisparity(const std::string& path, const cv::Mat& disparity,
                    DisparityFormat format = DisparityFormat::kAuto, double scale16 = 1.0 / 256.0);

}  // namespace xhmap::io

#endif  // XHMAP_IO_DISPARITY_IO_H_
