#ifndef XHMAP_STEREO_RECTIFIER_H_
#define XHMAP_STEREO_RECTIFIER_H_

#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

#include "services/camera/stereo/option_problem.h"
#include "services/common/geometry/stereo_camera.h"

namespace xhmap::stereo {

// A calibration file that cannot be read or lacks an entry; the message names
// the file and the entry.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Intrinsics and rectification of a horizontal stereo pair, as
// cv::stereoRectify produces them. All matrices are CV_64FC1.
struct StereoCalibration {
  cv::Size image_size;  // [px] of the raw and of the rectified images
  cv::Mat k1, k2;       // 3x3 camera matrices
  cv::Mat d1, d2;       // distortion (1xN, N in {4, 5, 8, 12, 14}); empty = none
  cv::Mat r1, r2;       // 3x3 rectifying rotations
  cv::Mat p1, p2;       // 3x4 projections of the rectified cameras
};

// A calibration in which both cameras are the ideal pinhole 'camera' (no
// distortion, no rotation): rectification changes nothing.
StereoCalibration IdentityCalibration(const geometry::StereoCamera& camera);

// The first broken rule: matrix shapes, positive focal lengths, a right
// projection with P2[0,3] < 0 and P2[1,3] == 0 (horizontal, right camera to
// the right), equal rectified intrinsics of both sides (as with
// CALIB_ZERO_DISPARITY). Keys name the matrices ("P2", "image_size", ...).
std::optional<OptionProblem> FindCalibrationProblem(const StereoCalibration& calibration);

// The rectified geometry: f = P1[0,0], cx = P1[0,2], cy = P1[1,2],
// B = -P2[0,3] / P2[0,0] [m], and the image size.
geometry::StereoCamera RectifiedCamera(const StereoCalibration& calibration);

// Reads an OpenCV FileStorage file (YAML or XML) with K1, D1, R1, P1, K2, D2,
// R2, P2 (M1 and M2 are accepted for K1 and K2) and the image size as
// image_width + image_height or image_size ([width, height]). Throws
// CalibrationError naming the file and the missing or bad entry, including
// the rules of FindCalibrationProblem.
StereoCalibration LoadOpenCvStereoCalibration(const std::string& path);

// Undistorts and rectifies raw pairs with maps computed once.
class Rectifier {
 public:
  // Throws std::invalid_argument when FindCalibrationProblem finds one.
  explicit Rectifier(const StereoCalibration& calibration);

  // 'left' and 'right' must have the calibration's image size; any type
  // cv::remap takes (bilinear interpolation, constant 0 border).
  void Rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat* left_rect,
               cv::Mat* right_rect) const;

  const StereoCalibration& calibration() const { return calibration_; }
  const geometry::StereoCamera& camera() const { return camera_; }

 private:
  StereoCalibration calibration_;
  geometry::StereoCamera camera_;
  cv::Mat left_map_xy_, left_map_fraction_;
  cv::Mat right_map_xy_, right_map_fraction_;
};

}  // namespace xhmap::stereo

#endif  // XHMAP_STEREO_RECTIFIER_H_
