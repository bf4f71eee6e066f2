#include "services/common/program/disparity_options.h"

#include <exception>
#include <stdexcept>

#include "services/common/program/command_line.h"

namespace xhmap::program {

void AddDisparityFileOptions(CLI::App& app, DisparityFileOptions* options,
                             const std::string& format_option) {
  app.add_option(format_option, options->format,
                 "disparity file format: auto, plain8, plain16, kitti or pfm")
      ->check(CLI::Validator(
          [](std::string& name) -> std::string {
            try {
              io::ParseDisparityFormat(name);
            } catch (const std::exception& e) {
              return e.what();
            }
            return "";
          },
          ""))
      ->capture_default_str();
  app.add_option("--scale16", options->scale16, "disparity per count for plain16 (1/256)")
      ->check(Positive());
  const auto size_cap = IntegerIn(1, kLargestSizeCapPx);
  app.add_option("--max-width", options->size_limit.max_width_px,
                 "largest frame width read [px]; a larger file is refused before it is decoded")
      ->type_name("N")
      ->check(size_cap)
      ->capture_default_str();
  app.add_option("--max-height", options->size_limit.max_height_px,
                 "largest frame height read [px]; a larger file is refused before it is decoded")
      ->type_name("N")
      ->check(size_cap)
      ->capture_default_str();
}

DisparityFileReader::DisparityFileReader(const DisparityFileOptions& options)
    : format_(io::ParseDisparityFormat(options.format)),
      scale16_(options.scale16),
      size_limit_(options.size_limit) {}

cv::Mat DisparityFileReader::Read(const std::string& path) {
  cv::Mat frame = io::ReadDisparity(path, format_, scale16_, size_limit_);
  if (size_.empty()) size_ = frame.size();
  if (frame.size() != size_) {
    throw std::runtime_error(path + ": size differs from the first frame's");
  }
  return frame;
}

}  // namespace xhmap::program
