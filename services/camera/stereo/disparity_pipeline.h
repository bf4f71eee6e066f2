#ifndef XHMAP_STEREO_DISPARITY_PIPELINE_H_
#define XHMAP_STEREO_DISPARITY_PIPELINE_H_

#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "services/camera/stereo/frame_source.h"
#include "services/camera/stereo/rectifier.h"
#include "services/camera/stereo/stereo_matcher.h"
#include "services/common/geometry/stereo_camera.h"

namespace xhmap::stereo {

struct DisparityPipelineOptions {
  MatcherOptions matcher;
  // Raw pairs: rectify with this; the geometry is then its rectified one.
  std::optional<StereoCalibration> calibration;
  // Rectified pairs or ready disparities: their geometry (ignored when a
  // calibration is given).
  geometry::StereoCamera camera;
};

// One output frame: what a stereo_msgs/DisparityImage carries.
struct DisparityFrame {
  std::int64_t index = 0;
  double time_s = 0.0;            // [s] from the source
  cv::Mat disparity;              // CV_32FC1 [px], 0 = no match
  cv::Mat left_rectified;         // CV_8UC1; empty when the source gave a disparity
  geometry::StereoCamera camera;  // f, B, cx, cy of the rectified left camera
  DisparityRange range;           // min, max and step (delta_d) [px]
  cv::Rect valid_window;        // where matching is defined (the whole image for ready disparities)
  double valid_fraction = 0.0;  // share of the valid window holding a disparity
};

// Source -> (rectification) -> matcher, or a ready disparity passed through.
class DisparityPipeline {
 public:
  // Throws std::invalid_argument for bad matcher options or calibration.
  DisparityPipeline(std::unique_ptr<FrameSource> source, const DisparityPipelineOptions& options);

  // Fills 'out' with the next disparity frame; false at the end of the
  // stream. The matcher writes into out->disparity's buffer when it has the
  // right size: clone a frame to keep it past the next call. Throws SourceError when a frame's size
  // differs from the geometry's, and whatever the source throws.
  //
  // For matched frames range = MatcherDisparityRange(); for ready
  // disparities min = 0, max = the largest value of the frame and step =
  // the source's disparity_step_px().
  bool Next(DisparityFrame* out);

  const geometry::StereoCamera& camera() const { return camera_; }
  FrameSource& source() { return *source_; }

 private:
  std::unique_ptr<FrameSource> source_;
  std::optional<Rectifier> rectifier_;
  StereoMatcher matcher_;
  geometry::StereoCamera camera_;
  StereoFrame frame_;
  cv::Mat right_rectified_;
};

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_DISPARITY_PIPELINE_H_
