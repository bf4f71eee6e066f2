#include "services/camera/stereo/image_pair_source.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace xhmap::stereo {
namespace {

std::optional<OptionProblem> FindSpecProblem(const std::string& key, const FileSequenceSpec& s) {
  if (s.pattern.empty() == s.files.empty()) {
    return OptionProblem{key, "give either a pattern or a list of files, not both or neither"};
  }
  if (s.start_index < 0) {
    return OptionProblem{key + ".start_index",
                         "got " + std::to_string(s.start_index) + ", expected >= 0"};
  }
  if (!s.pattern.empty()) {
    try {
      NumberedPattern pattern(s.pattern);
    } catch (const std::invalid_argument& e) {
      return OptionProblem{key + ".pattern", e.what()};
    }
  }
  return std::nullopt;
}

cv::Mat ReadGrey(const std::string& path) {
  cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw SourceError(path + ": cannot be read as an image");
  return image;
}

std::string SizeText(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace

std::optional<OptionProblem> FindImagePairSourceOptionsProblem(const ImagePairSourceOptions& o) {
  if (!(o.rate_hz > 0.0) || !std::isfinite(o.rate_hz)) {
    return OptionProblem{"rate_hz", "got " + std::to_string(o.rate_hz) + ", expected > 0"};
  }
  if (auto p = FindSpecProblem("left", o.left)) return p;
  if (auto p = FindSpecProblem("right", o.right)) return p;
  if (o.left.pattern.empty() != o.right.pattern.empty()) {
    return OptionProblem{"right", "left and right must both be patterns or both be lists"};
  }
  return std::nullopt;
}

namespace {

const ImagePairSourceOptions& Checked(const ImagePairSourceOptions& o) {
  if (const auto problem = FindImagePairSourceOptionsProblem(o)) {
    throw std::invalid_argument("image pair source option " + problem->ToString());
  }
  return o;
}

}  // namespace

ImagePairSource::ImagePairSource(const ImagePairSourceOptions& options)
    : options_(Checked(options)), left_(options.left), right_(options.right) {
  if (left_.size() && right_.size() && *left_.size() != *right_.size()) {
    throw SourceError("image pairs: " + std::to_string(*left_.size()) + " left files (" +
                      left_.Describe() + ") but " + std::to_string(*right_.size()) +
                      " right files (" + right_.Describe() + ")");
  }
  if (!left_.Path(0)) {
    throw SourceError("image pairs: the first left file does not exist: " + left_.Describe());
  }
}

bool ImagePairSource::Next(StereoFrame* frame) {
  std::optional<std::string> left_path = left_.Path(position_);
  if (!left_path && options_.loop && position_ > 0) {
    position_ = 0;
    left_path = left_.Path(position_);
  }
  if (!left_path) return false;
  const std::optional<std::string> right_path = right_.Path(position_);
  if (!right_path) {
    throw SourceError(*left_path + ": no right image to pair with (" + right_.Describe() + ")");
  }
  cv::Mat left = ReadGrey(*left_path);
  cv::Mat right = ReadGrey(*right_path);
  if (left.size() != right.size()) {
    throw SourceError(*right_path + ": is " + SizeText(right.size()) + " but " + *left_path +
                      " is " + SizeText(left.size()));
  }
  if (size_.empty()) size_ = left.size();
  if (left.size() != size_) {
    throw SourceError(*left_path + ": is " + SizeText(left.size()) +
                      " but the sequence started with " + SizeText(size_));
  }
  frame->index = index_;
  frame->time_s = static_cast<double>(index_) / options_.rate_hz;
  frame->left = std::move(left);
  frame->right = std::move(right);
  frame->disparity.release();
  ++position_;
  ++index_;
  return true;
}

std::string ImagePairSource::Describe() const {
  return "image pairs " + left_.Describe() + " | " + right_.Describe();
}

}  // namespace xhmap::stereo
