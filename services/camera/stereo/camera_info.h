#ifndef XHMAP_STEREO_CAMERA_INFO_H_
#define XHMAP_STEREO_CAMERA_INFO_H_

#include <string>

#include <opencv2/core.hpp>

#include "services/camera/stereo/rectifier.h"

namespace xhmap::stereo {

// One camera of a ROS camera_info calibration file (as the ROS camera
// calibrator writes it; camera_info_options.h reads the files):
//   image_width, image_height        [px]
//   camera_name                      (optional)
//   distortion_model                 plumb_bob | rational_polynomial (optional)
//   camera_matrix, distortion_coefficients, rectification_matrix,
//   projection_matrix                {rows, cols, data: [row-major values]}
// Matrices are CV_64FC1: K 3x3, D 1xN, R 3x3, P 3x4.
struct CameraInfo {
  cv::Size image_size;
  std::string camera_name;
  std::string distortion_model = "plumb_bob";
  cv::Mat k, d, r, p;
};

// Combines the left and right camera_info into a stereo calibration. Throws
// std::invalid_argument when the sizes differ or the pair breaks a rule of
// FindCalibrationProblem.
StereoCalibration StereoCalibrationFromCameraInfo(const CameraInfo& left, const CameraInfo& right);

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_CAMERA_INFO_H_
