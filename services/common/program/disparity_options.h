#ifndef XHMAP_PROGRAM_DISPARITY_OPTIONS_H_
#define XHMAP_PROGRAM_DISPARITY_OPTIONS_H_

#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "services/common/disparity_io/disparity_io.h"

namespace xhmap::program {

// The largest --max-width and --max-height [px]: a 16384 x 16384 float frame
// is 1 GiB.
inline constexpr int kLargestSizeCapPx = 16384;

// How the programs that read disparity files decode them.
struct DisparityFileOptions {
  std::string format = "auto";  // a name ParseDisparityFormat takes
  double scale16 = 1.0 / 256.0;
  io::ImageSizeLimit size_limit;
};

// --format (or 'format_option', for a program whose --format is another
// thing), --scale16, --max-width and --max-height into 'options'.
void AddDisparityFileOptions(CLI::App& app, DisparityFileOptions* options,
                             const std::string& format_option = "--format");

// Reads frames of one size: the first sets it, a later one of another size
// is refused. Throws io::DisparityIoError or std::runtime_error naming the
// file.
class DisparityFileReader {
 public:
  explicit DisparityFileReader(const DisparityFileOptions& options);
  cv::Mat Read(const std::string& path);
  // Of the first frame read (empty before).
  cv::Size size() const { return size_; }

 private:
  io::DisparityFormat format_;
  double scale16_;
  io::ImageSizeLimit size_limit_;
  cv::Size size_;
};

}  // namespace xhmap::program

#endif  // XHMAP_PROGRAM_DISPARITY_OPTIONS_H_
