#ifndef XHMAP_STEREO_FRAME_SOURCE_H_
#define XHMAP_STEREO_FRAME_SOURCE_H_

#include <cstdint>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

namespace xhmap::stereo {

// A source that cannot be opened or read (missing device, unreadable or
// mismatched file). The message names the device or file.
class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One frame of a stereo stream. Pair sources fill 'left' and 'right'; replay
// and ground-truth sources fill 'disparity' (and may leave the images empty).
struct StereoFrame {
  std::int64_t index = 0;  // 0, 1, 2, ... in delivery order; keeps counting when a source loops
  double time_s = 0.0;     // [s] since the start of the stream; non-decreasing
  cv::Mat left;            // CV_8UC1
  cv::Mat right;           // CV_8UC1, same size as 'left'
  cv::Mat disparity;       // CV_32FC1 [px], 0 = no match

  bool has_pair() const { return !left.empty() && !right.empty(); }
  bool has_disparity() const { return !disparity.empty(); }
};

// A stream of stereo frames. Finite sources (files, a scene with a frame
// count) end, or start again from their first frame when told to loop;
// index and time_s keep increasing across the restart.
class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // Fills 'frame' with the next frame and returns true, or returns false at
  // the end of the stream. Throws SourceError when a frame exists but cannot
  // be read.
  virtual bool Next(StereoFrame* frame) = 0;

  // What the source reads, for log lines ("files left_%06d.png ...").
  virtual std::string Describe() const = 0;

  // Disparity resolution of the frames' 'disparity' [px]: 1/16 for matched
  // or continuous values, 1 for 8-bit files, 1/256 for KITTI files.
  virtual double disparity_step_px() const { return 1.0 / 16.0; }
};

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_FRAME_SOURCE_H_
