#include "services/camera/stereo/video_source.h"

#include <cctype>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace xhmap::stereo {
namespace {

bool IsIndex(const std::string& device) {
  if (device.empty() || device.size() > 4) return false;
  for (const char c : device) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

void Open(cv::VideoCapture* capture, const std::string& device, const std::string& role,
          const VideoSourceOptions& o) {
  bool opened = false;
  try {
    opened = IsIndex(device) ? capture->open(std::stoi(device), cv::CAP_ANY)
                             : capture->open(device, cv::CAP_ANY);
  } catch (const cv::Exception& e) {
    throw SourceError("cannot open video device '" + device + "' (" + role + "): " + e.err);
  }
  if (!opened || !capture->isOpened()) {
    throw SourceError("cannot open video device '" + device + "' (" + role +
                      "): no such device or file, or no backend can read it");
  }
  if (o.width > 0) capture->set(cv::CAP_PROP_FRAME_WIDTH, o.width);
  if (o.height > 0) capture->set(cv::CAP_PROP_FRAME_HEIGHT, o.height);
  if (o.fps > 0.0) capture->set(cv::CAP_PROP_FPS, o.fps);
}

const VideoSourceOptions& Checked(const VideoSourceOptions& o) {
  if (const auto problem = FindVideoSourceOptionsProblem(o)) {
    throw std::invalid_argument("video source option " + problem->ToString());
  }
  return o;
}

}  // namespace

void ToGrey8(const cv::Mat& frame, cv::Mat* grey) {
  cv::Mat eight_bit;
  if (frame.depth() == CV_8U) {
    eight_bit = frame;
  } else if (frame.depth() == CV_16U) {
    frame.convertTo(eight_bit, CV_8U, 1.0 / 256.0);
  } else {
    throw SourceError("video frame of unsupported depth " + std::to_string(frame.depth()));
  }
  switch (eight_bit.channels()) {
    case 1:
      eight_bit.copyTo(*grey);
      break;
    case 3:
      cv::cvtColor(eight_bit, *grey, cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(eight_bit, *grey, cv::COLOR_BGRA2GRAY);
      break;
    default:
      throw SourceError("video frame with " + std::to_string(eight_bit.channels()) +
                        " channels; expected 1, 3 or 4");
  }
}

void SplitSideBySide(const cv::Mat& frame, cv::Mat* left, cv::Mat* right) {
  if (frame.empty()) throw SourceError("side-by-side frame is empty");
  if (frame.cols % 2 != 0) {
    throw SourceError("side-by-side frame is " + std::to_string(frame.cols) +
                      " px wide; expected an even width (left | right)");
  }
  const int half = frame.cols / 2;
  ToGrey8(frame(cv::Rect(0, 0, half, frame.rows)), left);
  ToGrey8(frame(cv::Rect(half, 0, half, frame.rows)), right);
}

VideoSource::VideoSource(const VideoSourceOptions& options) : options_(Checked(options)) {
  const bool sbs = options_.layout == VideoLayout::kSideBySide;
  Open(&left_, options_.left_device, sbs ? "side-by-side" : "left", options_);
  if (!sbs) Open(&right_, options_.right_device, "right", options_);
  start_ = std::chrono::steady_clock::now();
}

bool VideoSource::Grab() {
  const bool sbs = options_.layout == VideoLayout::kSideBySide;
  bool ok = left_.grab();
  if (!sbs) ok = right_.grab() && ok;
  return ok;
}

bool VideoSource::Next(StereoFrame* frame) {
  const bool sbs = options_.layout == VideoLayout::kSideBySide;
  bool ok = Grab();
  if (!ok && options_.loop) {
    // Only files can be rewound; for a live device this grab fails again.
    left_.set(cv::CAP_PROP_POS_FRAMES, 0);
    if (!sbs) right_.set(cv::CAP_PROP_POS_FRAMES, 0);
    ok = Grab();
  }
  if (!ok) return false;
  const auto grabbed = std::chrono::steady_clock::now();
  if (!left_.retrieve(raw_left_) || raw_left_.empty()) return false;
  if (sbs) {
    SplitSideBySide(raw_left_, &frame->left, &frame->right);
  } else {
    if (!right_.retrieve(raw_right_) || raw_right_.empty()) return false;
    ToGrey8(raw_left_, &frame->left);
    ToGrey8(raw_right_, &frame->right);
    if (frame->left.size() != frame->right.size()) {
      throw SourceError("video devices '" + options_.left_device + "' and '" +
                        options_.right_device + "' deliver different frame sizes");
    }
  }
  frame->index = index_++;
  frame->time_s = std::chrono::duration<double>(grabbed - start_).count();
  frame->disparity.release();
  return true;
}

std::string VideoSource::Describe() const {
  if (options_.layout == VideoLayout::kSideBySide) {
    return "side-by-side video '" + options_.left_device + "'";
  }
  return "video '" + options_.left_device + "' | '" + options_.right_device + "'";
}

}  // namespace xhmap::stereo
