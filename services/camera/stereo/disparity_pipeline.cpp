#include "services/camera/stereo/disparity_pipeline.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace xhmap::stereo {
namespace {

void CheckSize(const cv::Mat& image, const geometry::StereoCamera& camera, const char* what) {
  if (image.cols != camera.width || image.rows != camera.height) {
    throw SourceError(std::string(what) + " is " + std::to_string(image.cols) + "x" +
                      std::to_string(image.rows) + " but the camera geometry is " +
                      std::to_string(camera.width) + "x" + std::to_string(camera.height));
  }
}

// Smallest positive finite value of a CV_32FC1 or CV_8UC1 image, +infinity
// when there is none.
double SmallestPositive(const cv::Mat& image) {
  double smallest = std::numeric_limits<double>::infinity();
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const double d =
          image.type() == CV_32FC1 ? image.ptr<float>(v)[u] : image.ptr<std::uint8_t>(v)[u];
      if (d > 0.0 && d < smallest) smallest = d;
    }
  }
  return smallest;
}

double ValidFraction(const cv::Mat& disparity, cv::Rect window) {
  if (window.empty()) return 0.0;
  const cv::Mat inside = disparity(window);
  int valid = 0;
  for (int v = 0; v < inside.rows; ++v) {
    const float* row = inside.ptr<float>(v);
    for (int u = 0; u < inside.cols; ++u) valid += row[u] > 0.0f ? 1 : 0;
  }
  return static_cast<double>(valid) / static_cast<double>(window.area());
}

}  // namespace

DisparityPipeline::DisparityPipeline(std::unique_ptr<FrameSource> source,
                                     const DisparityPipelineOptions& options)
    : source_(std::move(source)), matcher_(options.matcher), camera_(options.camera) {
  if (!source_) throw std::invalid_argument("disparity pipeline: no frame source");
  if (options.calibration) {
    rectifier_.emplace(*options.calibration);
    camera_ = rectifier_->camera();
  }
  if (!(camera_.focal_px > 0.0) || !(camera_.baseline_m > 0.0) || camera_.width <= 0 ||
      camera_.height <= 0) {
    throw std::invalid_argument(
        "disparity pipeline: the camera needs a positive focal_px, "
        "baseline_m, width and height");
  }
}

bool DisparityPipeline::Next(DisparityFrame* out) {
  if (!source_->Next(&frame_)) return false;
  out->index = frame_.index;
  out->time_s = frame_.time_s;
  out->camera = camera_;
  if (frame_.has_disparity()) {
    CheckSize(frame_.disparity, camera_, "a disparity frame");
    out->disparity = frame_.disparity;
    if (frame_.left.empty()) {
      out->left_rectified.release();
    } else {
      out->left_rectified = frame_.left;
    }
    double max_value = 0.0;
    cv::minMaxLoc(out->disparity, nullptr, &max_value);
    const double step = source_->disparity_step_px();
    out->range = DisparityRange{std::min(step, SmallestPositive(out->disparity)), max_value, step};
    out->valid_window = cv::Rect(0, 0, out->disparity.cols, out->disparity.rows);
  } else {
    if (!frame_.has_pair()) throw SourceError(source_->Describe() + ": a frame without images");
    CheckSize(frame_.left, camera_, "a stereo frame");
    if (rectifier_) {
      rectifier_->Rectify(frame_.left, frame_.right, &out->left_rectified, &right_rectified_);
      matcher_.Compute(out->left_rectified, right_rectified_, &out->disparity);
    } else {
      out->left_rectified = frame_.left;
      matcher_.Compute(frame_.left, frame_.right, &out->disparity);
    }
    out->range = MatcherDisparityRange(matcher_.options());
    out->valid_window = ValidWindow(out->disparity.size(), matcher_.options());
  }
  out->valid_fraction = ValidFraction(out->disparity, out->valid_window);
  return true;
}

}  // namespace xhmap::stereo
