#include "services/camera/stereo/camera_info.h"

#include <stdexcept>
#include <string>

namespace xhmap::stereo {

StereoCalibration StereoCalibrationFromCameraInfo(const CameraInfo& left, const CameraInfo& right) {
  if (left.image_size != right.image_size) {
    throw std::invalid_argument("camera_info: left is " + std::to_string(left.image_size.width) +
                                "x" + std::to_string(left.image_size.height) + " but right is " +
                                std::to_string(right.image_size.width) + "x" +
                                std::to_string(right.image_size.height));
  }
  StereoCalibration c;
  c.image_size = left.image_size;
  c.k1 = left.k.clone();
  c.d1 = left.d.cols == 0 ? cv::Mat() : left.d.clone();
  c.r1 = left.r.clone();
  c.p1 = left.p.clone();
  c.k2 = right.k.clone();
  c.d2 = right.d.cols == 0 ? cv::Mat() : right.d.clone();
  c.r2 = right.r.clone();
  c.p2 = right.p.clone();
  if (const auto problem = FindCalibrationProblem(c)) {
    throw std::invalid_argument("camera_info pair: " + problem->ToString());
  }
  return c;
}

}  // namespace xhmap::stereo
