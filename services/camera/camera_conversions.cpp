#include "services/camera/camera_conversions.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "services/common/geometry/frames.h"
#include "services/common/service/diagnostics.h"
#include "services/common/service/transforms.h"

namespace xhmap::camera {
namespace {

// The messages say is_bigendian = 0 and the pixels are copied as they lie in
// memory, which is only right on a little-endian host.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "image bytes are copied verbatim and declared little endian");

// Copies 'image' row by row into 'out' (step = bytes of one row, no padding);
// resize keeps the vector's capacity, so equal sizes never reallocate.
void CopyImage(const cv::Mat& image, const char* encoding,
               const std_msgs::msg::dds_::Header_& header, sensor_msgs::msg::dds_::Image_& out) {
  const std::size_t row_bytes = static_cast<std::size_t>(image.cols) * image.elemSize();
  out.header(header);
  out.height(static_cast<std::uint32_t>(image.rows));
  out.width(static_cast<std::uint32_t>(image.cols));
  if (out.encoding() != encoding) out.encoding(encoding);
  out.is_bigendian(0);
  out.step(static_cast<std::uint32_t>(row_bytes));
  std::vector<std::uint8_t>& data = out.data();
  data.resize(row_bytes * static_cast<std::size_t>(image.rows));
  if (image.isContinuous()) {
    if (!data.empty()) std::memcpy(data.data(), image.data, data.size());
    return;
  }
  for (int v = 0; v < image.rows; ++v) {
    std::memcpy(data.data() + row_bytes * static_cast<std::size_t>(v), image.ptr(v), row_bytes);
  }
}

}  // namespace

void ToDisparityImageMessage(const stereo::DisparityFrame& frame, double stamp_s,
                             const std::string& frame_id,
                             stereo_msgs::msg::dds_::DisparityImage_& out) {
  if (frame.disparity.type() != CV_32FC1) {
    throw std::invalid_argument("disparity frame " + std::to_string(frame.index) +
                                ": expected a CV_32FC1 image");
  }
  std_msgs::msg::dds_::Header_& header = out.header();
  service::SetStamp(header.stamp(), stamp_s);
  if (header.frame_id() != frame_id) header.frame_id(frame_id);
  CopyImage(frame.disparity, kDisparityEncoding, header, out.image());
  out.f(static_cast<float>(frame.camera.focal_px));
  out.t(static_cast<float>(frame.camera.baseline_m));
  // A zero-size window means "the whole image" to ROS readers, which is
  // also what an empty cv::Rect maps to.
  const cv::Rect& w = frame.valid_window;
  out.valid_window().x_offset(static_cast<std::uint32_t>(w.x));
  out.valid_window().y_offset(static_cast<std::uint32_t>(w.y));
  out.valid_window().height(static_cast<std::uint32_t>(w.height));
  out.valid_window().width(static_cast<std::uint32_t>(w.width));
  out.valid_window().do_rectify(false);
  out.min_disparity(static_cast<float>(frame.range.min_px));
  out.max_disparity(static_cast<float>(frame.range.max_px));
  out.delta_d(static_cast<float>(frame.range.step_px));
}

void ToStaticTransformsMessage(const CameraFrames& frames, const geometry::CameraMounting& mounting,
                               double stamp_s, tf2_msgs::msg::dds_::TFMessage_& out) {
  out.transforms().resize(2);
  service::FillTransform(frames.base, frames.camera, geometry::BaseToCameraLink(mounting), stamp_s,
                         out.transforms()[0]);
  service::FillTransform(frames.camera, frames.optical, geometry::CameraLinkToOptical(), stamp_s,
                         out.transforms()[1]);
}

void ToMonoImageMessage(const cv::Mat& mono8, const std_msgs::msg::dds_::Header_& header,
                        sensor_msgs::msg::dds_::Image_& out) {
  if (mono8.type() != CV_8UC1) {
    throw std::invalid_argument("rectified left image: expected a CV_8UC1 image");
  }
  CopyImage(mono8, kMonoEncoding, header, out);
}

}  // namespace xhmap::camera
