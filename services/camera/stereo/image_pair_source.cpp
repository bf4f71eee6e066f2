#include "services/camera/stereo/image_pair_source.h"

#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "services/common/disparity_io/image_header.h"

namespace xhmap::stereo {
namespace {

// Reads an image as 8-bit grey once its header is within 'limit'. Only the
// formats whose header io::ReadImageHeader reads (PNG, PNM, PFM, JPEG, BMP)
// get that far: OpenCV has no call that gives the size of other formats
// before decoding them, and its own guard is a process-wide pixel count taken
// from the environment once, not the configured width and height, so the
// rest are refused rather than decoded unchecked.
cv::Mat ReadGrey(const std::string& path, const io::ImageSizeLimit& limit) {
  io::ImageHeader header;
  cv::Mat image;
  try {
    header = io::ReadCheckedImageHeader(path, limit);
    image = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) throw SourceError(path + ": cannot be read as an image");
    // The decoder reads the header again itself; what it made must be what
    // was checked.
    if (!io::DecodedSizeMatches(header, image.cols, image.rows)) {
      throw SourceError(path + ": decoded to " + std::to_string(image.cols) + "x" +
                        std::to_string(image.rows) + " but its header declares " +
                        std::to_string(header.width_px) + "x" + std::to_string(header.height_px));
    }
    io::CheckImageSize(path, image.cols, image.rows, limit);
  } catch (const io::ImageHeaderError& e) {
    throw SourceError(e.what());
  } catch (const cv::Exception& e) {
    throw SourceError(path + ": cannot be decoded: " + e.what());
  }
  return image;
}

std::string SizeText(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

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
  cv::Mat left = ReadGrey(*left_path, options_.max_image);
  cv::Mat right = ReadGrey(*right_path, options_.max_image);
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
