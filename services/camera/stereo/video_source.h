#ifndef XHMAP_STEREO_VIDEO_SOURCE_H_
#define XHMAP_STEREO_VIDEO_SOURCE_H_

#include <chrono>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "services/camera/stereo/frame_source.h"
#include "services/camera/stereo/media_source_options.h"

namespace xhmap::stereo {

// Converts a grabbed frame (grey, BGR or BGRA; 8 or 16 bit) to CV_8UC1.
void ToGrey8(const cv::Mat& frame, cv::Mat* grey);

// Splits a side-by-side frame into its left and right halves, as CV_8UC1.
// Throws SourceError when the frame is empty or its width is odd.
void SplitSideBySide(const cv::Mat& frame, cv::Mat* left, cv::Mat* right);

// Live stereo from cv::VideoCapture. time_s is measured on a steady clock
// from the opening of the devices to each grab.
class VideoSource : public FrameSource {
 public:
  // Opens the device(s); throws SourceError naming a device that cannot be
  // opened, std::invalid_argument for bad options.
  explicit VideoSource(const VideoSourceOptions& options);

  // Grabs both devices first, then decodes, to keep the two exposures close.
  // Returns false when a device stops delivering (end of a video file).
  bool Next(StereoFrame* frame) override;
  std::string Describe() const override;

 private:
  bool Grab();

  VideoSourceOptions options_;
  cv::VideoCapture left_;
  cv::VideoCapture right_;
  cv::Mat raw_left_, raw_right_;
  std::chrono::steady_clock::time_point start_;
  std::int64_t index_ = 0;
};

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_VIDEO_SOURCE_H_
