#include "services/obstacle/obstacle_conversions.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "services/common/geometry/orientation.h"

namespace xhmap::obstacle {

const char* ToString(BadSample kind) {
  switch (kind) {
    case BadSample::kNone:
      return "none";
    case BadSample::kEncoding:
      return "encoding";
    case BadSample::kDimensions:
      return "dimensions";
    case BadSample::kDataSize:
      return "data_size";
    case BadSample::kGeometry:
      return "geometry";
    case BadSample::kTimestamp:
      return "timestamp";
    case BadSample::kOrientation:
      return "orientation";
    case BadSample::kFutureStamp:
      return "future_stamp";
    case BadSample::kMalformed:
      return "malformed";
    case BadSample::kOversized:
      return "oversized";
    case BadSample::kCount:
      break;
  }
  return "unknown";
}

BadSample ViewDisparity(const stereo_msgs::msg::dds_::DisparityImage_& msg, double cx_px,
                        double cy_px, cv::Mat& view, geometry::StereoIntrinsics& geometry,
                        const FrameLimits& limits) {
  const auto& image = msg.image();
  double stamp = 0.0;
  if (StampSeconds(msg.header().stamp(), stamp) != BadSample::kNone) return BadSample::kTimestamp;
  int type = -1;
  std::size_t pixel_bytes = 0;
  if (image.encoding() == "32FC1") {
    if (image.is_bigendian() != 0) return BadSample::kEncoding;
    type = CV_32FC1;
    pixel_bytes = 4;
  } else if (image.encoding() == "8UC1" || image.encoding() == "mono8") {
    type = CV_8UC1;
    pixel_bytes = 1;
  } else {
    return BadSample::kEncoding;
  }
  const unsigned w = image.width(), h = image.height();
  if (w == 0 || h == 0 || w > limits.max_width_px || h > limits.max_height_px) {
    return BadSample::kDimensions;
  }
  if (image.step() < w * pixel_bytes || image.step() % pixel_bytes != 0) {
    return BadSample::kDimensions;
  }
  if (image.data().size() < static_cast<std::size_t>(image.step()) * h) {
    return BadSample::kDataSize;
  }
  if (!std::isfinite(msg.f()) || msg.f() <= 0.0f || !std::isfinite(msg.t()) || msg.t() <= 0.0f) {
    return BadSample::kGeometry;
  }
  geometry.focal_px = msg.f();
  geometry.baseline_m = msg.t();
  geometry.cx_px = cx_px >= 0.0 ? cx_px : (w - 1) / 2.0;
  geometry.cy_px = cy_px >= 0.0 ? cy_px : (h - 1) / 2.0;
  view = cv::Mat(static_cast<int>(h), static_cast<int>(w), type,
                 const_cast<std::uint8_t*>(image.data().data()), image.step());
  return BadSample::kNone;
}

bool DropBelowMinDisparity(float min_disparity, double lowest_counted_px, cv::Mat& view) {
  if (!(std::isfinite(min_disparity) && min_disparity > std::max(lowest_counted_px, 0.0))) {
    return false;
  }
  if (view.type() == CV_32FC1) {
    // THRESH_TOZERO keeps values above the threshold: just below min keeps
    // min and zeroes everything under it (NaN too, which is no match anyway).
    const float below = std::nextafter(min_disparity, 0.0f);
    cv::threshold(view, view, below, 0.0, cv::THRESH_TOZERO);
  } else {
    // Integer disparities: d >= min exactly when d > ceil(min) - 1.
    cv::threshold(view, view, std::ceil(min_disparity) - 1.0, 0.0, cv::THRESH_TOZERO);
  }
  return true;
}

BadSample TiltFromImu(const sensor_msgs::msg::dds_::Imu_& msg, geometry::RollPitch& tilt) {
  double stamp = 0.0;
  if (StampSeconds(msg.header().stamp(), stamp) != BadSample::kNone) return BadSample::kTimestamp;
  const auto& o = msg.orientation();
  if (geometry::RollPitchFromOrientation(Eigen::Quaterniond(o.w(), o.x(), o.y(), o.z()), &tilt) !=
      geometry::OrientationStatus::kOk) {
    return BadSample::kOrientation;
  }
  return BadSample::kNone;
}

bool RollRateFromImu(const sensor_msgs::msg::dds_::Imu_& msg, double& roll_rate_radps) {
  if (msg.angular_velocity_covariance()[0] == -1.0) return false;
  const double rate = msg.angular_velocity().x();
  if (!std::isfinite(rate)) return false;
  roll_rate_radps = rate;
  return true;
}

namespace {

// Row-major 3x3 from an x-y 2x2 block; z variance -1 (unknown).
void FillCovariance3(const Eigen::Matrix2d& c, std::array<double, 9>& out) {
  out.fill(0.0);
  out[0] = c(0, 0);
  out[1] = c(0, 1);
  out[3] = c(1, 0);
  out[4] = c(1, 1);
  out[8] = -1.0;
}

}  // namespace

void ToObstacleArrayMessage(const std::vector<tracking::TrackedObstacle>& tracks,
                            const std_msgs::msg::dds_::Header_& header,
                            xhmap_msgs::msg::dds_::ObstacleArray_& out) {
  out.header(header);
  std::size_t n = 0;
  for (const auto& t : tracks) n += t.confirmed ? 1 : 0;
  out.obstacles().resize(n);
  std::size_t i = 0;
  for (const auto& t : tracks) {
    if (!t.confirmed) continue;
    auto& o = out.obstacles()[i++];
    o.id(static_cast<std::uint32_t>(t.id));
    o.position().x(t.position_m.x());
    o.position().y(t.position_m.y());
    o.position().z(0.0);
    FillCovariance3(t.position_covariance_m2, o.position_covariance());
    o.velocity().x(t.velocity_mps.x());
    o.velocity().y(t.velocity_mps.y());
    o.velocity().z(0.0);
    FillCovariance3(t.velocity_covariance_m2ps2, o.velocity_covariance());
    o.size().x(t.depth_m);
    o.size().y(t.width_m);
    o.size().z(0.0);
    o.detection_count(static_cast<std::uint32_t>(t.detection_count));
    o.age(t.age_s);
  }
}

void ToMonoImageMessage(const cv::Mat& mono8, const std_msgs::msg::dds_::Header_& header,
                        sensor_msgs::msg::dds_::Image_& out) {
  if (mono8.type() != CV_8UC1) throw std::invalid_argument("mono8 image: expected CV_8UC1");
  out.header(header);
  out.height(static_cast<std::uint32_t>(mono8.rows));
  out.width(static_cast<std::uint32_t>(mono8.cols));
  if (out.encoding() != "mono8") out.encoding("mono8");
  out.is_bigendian(0);
  out.step(static_cast<std::uint32_t>(mono8.cols));
  out.data().resize(mono8.total());
  if (out.data().empty()) return;
  mono8.copyTo(cv::Mat(mono8.rows, mono8.cols, CV_8UC1, out.data().data()));
}

}  // namespace xhmap::obstacle
