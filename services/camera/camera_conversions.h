#ifndef XHMAP_CAMERA_CAMERA_CONVERSIONS_H_
#define XHMAP_CAMERA_CAMERA_CONVERSIONS_H_

#include <string>

#include <opencv2/core.hpp>

#include "DisparityImagePubSubTypes.h"
#include "ImagePubSubTypes.h"
#include "TFMessagePubSubTypes.h"
#include "services/camera/camera_service_options.h"
#include "services/camera/stereo/disparity_pipeline.h"
#include "services/common/geometry/stereo_camera.h"

// The one place that knows how the camera core's frames are laid out as
// stereo_msgs/DisparityImage and sensor_msgs/Image, and its mounting as
// tf2_msgs/TFMessage.
namespace xhmap::camera {

// Encodings as sensor_msgs/image_encodings spells them.
constexpr const char* kDisparityEncoding = "32FC1";
constexpr const char* kMonoEncoding = "mono8";

// Fills a stereo_msgs/DisparityImage from a core frame, reusing the buffers of
// 'out' (the pixel vector keeps its capacity across frames of one size).
// header.stamp = stamp_s [s since the epoch], header.frame_id = frame_id, and
// image.header equal to header. image: 32FC1 [px] (0 = no match, below
// min_disparity, which is positive), little endian, step = 4 * width, rows
// packed. f = focal length [px], t = baseline [m], min/max_disparity and
// delta_d [px] from frame.range, valid_window from
// frame.valid_window (do_rectify false). Throws std::invalid_argument when
// frame.disparity is not CV_32FC1.
void ToDisparityImageMessage(const stereo::DisparityFrame& frame, double stamp_s,
                             const std::string& frame_id,
                             stereo_msgs::msg::dds_::DisparityImage_& out);

// Fills a sensor_msgs/Image (mono8, step = width, rows packed) from a CV_8UC1
// image with the given header, reusing the buffers of 'out'. Throws
// std::invalid_argument when 'mono8' is not CV_8UC1.
void ToMonoImageMessage(const cv::Mat& mono8, const std_msgs::msg::dds_::Header_& header,
                        sensor_msgs::msg::dds_::Image_& out);

// The camera's static transforms for rt/tf_static, stamped stamp_s [s since
// the epoch]: frames.base -> frames.camera (the mounting: the left optical
// centre height_m above the base origin, rotated by pitch and roll) and
// frames.camera -> frames.optical (the REP-103 optical rotation). One
// message holds both: a late joiner gets the last sample only.
void ToStaticTransformsMessage(const CameraFrames& frames, const geometry::CameraMounting& mounting,
                               double stamp_s, tf2_msgs::msg::dds_::TFMessage_& out);

}  // namespace xhmap::camera

#endif  // XHMAP_CAMERA_CAMERA_CONVERSIONS_H_
