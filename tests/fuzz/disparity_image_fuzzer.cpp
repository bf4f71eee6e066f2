// Bytes of an rt/stereo/disparity sample as the obstacle service takes them:
// deserialization, then the stamp and ViewDisparity checks; a frame that
// passes is read pixel by pixel, as the pipeline does.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <opencv2/core.hpp>

#include "DisparityImagePubSubTypes.h"
#include "services/common/dds/checked_type.h"
#include "services/obstacle/obstacle_conversions.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using Message = stereo_msgs::msg::dds_::DisparityImage_;

// Sum over every pixel of the view.
double SumPixels(const cv::Mat& view) {
  double sum = 0.0;
  for (int r = 0; r < view.rows; ++r) {
    if (view.type() == CV_32FC1) {
      const float* row = view.ptr<float>(r);
      for (int c = 0; c < view.cols; ++c) sum += std::isfinite(row[c]) ? row[c] : 0.0f;
    } else {
      const std::uint8_t* row = view.ptr<std::uint8_t>(r);
      for (int c = 0; c < view.cols; ++c) sum += row[c];
    }
  }
  return sum;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Message msg;
  if (xhmap::dds::DeserializeBytes<stereo_msgs::msg::dds_::DisparityImage_PubSubType>(
          data, size, msg, xhmap::fuzz::kMaxSampleBytes) != xhmap::dds::Received::kOk) {
    return 0;
  }
  double stamp_s = 0.0;
  if (xhmap::obstacle::StampSeconds(msg.header().stamp(), stamp_s) ==
      xhmap::obstacle::BadSample::kNone) {
    XHMAP_FUZZ_CHECK(std::isfinite(stamp_s) && stamp_s >= 0.0);
  }
  cv::Mat view;
  xhmap::geometry::StereoIntrinsics geometry;
  // Principal point from the image centre, and a configured one.
  for (const double c : {-1.0, 319.5}) {
    if (xhmap::obstacle::ViewDisparity(msg, c, c, view, geometry) !=
        xhmap::obstacle::BadSample::kNone) {
      continue;
    }
    XHMAP_FUZZ_CHECK(view.rows == static_cast<int>(msg.image().height()));
    XHMAP_FUZZ_CHECK(view.cols == static_cast<int>(msg.image().width()));
    XHMAP_FUZZ_CHECK(view.type() == CV_32FC1 || view.type() == CV_8UC1);
    XHMAP_FUZZ_CHECK(std::isfinite(geometry.focal_px) && geometry.focal_px > 0.0);
    XHMAP_FUZZ_CHECK(std::isfinite(geometry.baseline_m) && geometry.baseline_m > 0.0);
    XHMAP_FUZZ_CHECK(std::isfinite(geometry.cx_px) && std::isfinite(geometry.cy_px));
    xhmap::fuzz::Keep(SumPixels(view));
  }
  return 0;
}
