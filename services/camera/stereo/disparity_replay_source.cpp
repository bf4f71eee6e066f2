#include "services/camera/stereo/disparity_replay_source.h"

#include <cctype>
#include <filesystem>
#include <stdexcept>

#include "services/common/disparity_io/disparity_io.h"
#include "services/common/disparity_io/image_header.h"

namespace xhmap::stereo {
namespace {

const DisparityReplayOptions& Checked(const DisparityReplayOptions& o) {
  if (const auto problem = FindDisparityReplayOptionsProblem(o)) {
    throw std::invalid_argument("disparity replay option " + problem->ToString());
  }
  return o;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

io::DisparityFormat ResolveDisparityFormat(const std::string& path, io::DisparityFormat format,
                                           const io::ImageSizeLimit& limit) {
  io::ImageHeader header;
  try {
    header = io::ReadCheckedImageHeader(path, limit);
  } catch (const io::ImageHeaderError& e) {
    throw SourceError(e.what());
  }
  if (format != io::DisparityFormat::kAuto) return format;
  if (Lower(std::filesystem::path(path).extension().string()) == ".pfm") {
    return io::DisparityFormat::kPfm;
  }
  return header.bit_depth == 16 ? io::DisparityFormat::kKitti16 : io::DisparityFormat::kPlain8;
}

DisparityReplaySource::DisparityReplaySource(const DisparityReplayOptions& options)
    : options_(Checked(options)), files_(options.files) {
  const std::optional<std::string> first = files_.Path(0);
  if (!first)
    throw SourceError("disparity replay: the first file does not exist: " + files_.Describe());
  resolved_format_ = ResolveDisparityFormat(*first, options_.format, options_.max_image);
}

bool DisparityReplaySource::Next(StereoFrame* frame) {
  std::optional<std::string> path = files_.Path(position_);
  if (!path && options_.loop && position_ > 0) {
    position_ = 0;
    path = files_.Path(position_);
  }
  if (!path) return false;
  cv::Mat disparity;
  try {
    disparity = io::ReadDisparity(*path, resolved_format_, options_.scale16, options_.max_image);
  } catch (const io::DisparityIoError& e) {
    throw SourceError(e.what());
  }
  if (size_.empty()) size_ = disparity.size();
  if (disparity.size() != size_) {
    throw SourceError(*path + ": is " + std::to_string(disparity.cols) + "x" +
                      std::to_string(disparity.rows) + " but the sequence started with " +
                      std::to_string(size_.width) + "x" + std::to_string(size_.height));
  }
  frame->index = index_;
  frame->time_s = static_cast<double>(index_) / options_.rate_hz;
  frame->left.release();
  frame->right.release();
  frame->disparity = std::move(disparity);
  ++position_;
  ++index_;
  return true;
}

std::string DisparityReplaySource::Describe() const {
  return "disparity files " + files_.Describe();
}

double DisparityReplaySource::disparity_step_px() const {
  switch (resolved_format_) {
    case io::DisparityFormat::kPlain8:
      return 1.0;
    case io::DisparityFormat::kKitti16:
      return 1.0 / 256.0;
    case io::DisparityFormat::kPlain16:
      return options_.scale16;
    case io::DisparityFormat::kPfm:
    case io::DisparityFormat::kAuto:
      break;
  }
  return 1.0 / 16.0;
}

}  // namespace xhmap::stereo
