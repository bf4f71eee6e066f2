#include "services/camera/stereo/rectifier.h"

#include <cmath>
#include <filesystem>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace xhmap::stereo {
namespace {

// Rectified intrinsics of the two sides must agree to this [px].
constexpr double kIntrinsicsTolerancePx = 1e-3;

std::string SizeText(const cv::Mat& m) {
  return std::to_string(m.rows) + "x" + std::to_string(m.cols);
}

std::optional<OptionProblem> CheckShape(const std::string& key, const cv::Mat& m, int rows,
                                        int cols) {
  if (m.rows != rows || m.cols != cols || m.channels() != 1) {
    return OptionProblem{key, "got a " + SizeText(m) + " matrix, expected " + std::to_string(rows) +
                                  "x" + std::to_string(cols)};
  }
  return std::nullopt;
}

std::optional<OptionProblem> CheckDistortion(const std::string& key, const cv::Mat& d) {
  if (d.empty()) return std::nullopt;
  const int n = static_cast<int>(d.total());
  const bool vector_shape = (d.rows == 1 || d.cols == 1) && d.channels() == 1;
  if (!vector_shape || (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)) {
    return OptionProblem{key, "got a " + SizeText(d) +
                                  " matrix, expected 4, 5, 8, 12 or 14 coefficients in one row"};
  }
  return std::nullopt;
}

cv::Mat ToDouble(const cv::Mat& m) {
  cv::Mat out;
  if (!m.empty()) m.convertTo(out, CV_64F);
  return out;
}

cv::Mat CameraMatrix(const geometry::StereoCamera& c) {
  return (cv::Mat_<double>(3, 3) << c.focal_px, 0, c.cx_px, 0, c.focal_px, c.cy_px, 0, 0, 1);
}

}  // namespace

StereoCalibration IdentityCalibration(const geometry::StereoCamera& camera) {
  StereoCalibration c;
  c.image_size = cv::Size(camera.width, camera.height);
  c.k1 = CameraMatrix(camera);
  c.k2 = c.k1.clone();
  c.r1 = cv::Mat::eye(3, 3, CV_64F);
  c.r2 = cv::Mat::eye(3, 3, CV_64F);
  c.p1 = cv::Mat::zeros(3, 4, CV_64F);
  c.k1.copyTo(c.p1(cv::Rect(0, 0, 3, 3)));
  c.p2 = c.p1.clone();
  c.p2.at<double>(0, 3) = -camera.focal_px * camera.baseline_m;
  return c;
}

std::optional<OptionProblem> FindCalibrationProblem(const StereoCalibration& c) {
  if (c.image_size.width <= 0 || c.image_size.height <= 0) {
    return OptionProblem{"image_size", "got " + std::to_string(c.image_size.width) + "x" +
                                           std::to_string(c.image_size.height) +
                                           ", expected a positive width and height"};
  }
  const struct {
    const char* key;
    const cv::Mat& m;
    int rows, cols;
  } shapes[] = {{"K1", c.k1, 3, 3}, {"K2", c.k2, 3, 3}, {"R1", c.r1, 3, 3},
                {"R2", c.r2, 3, 3}, {"P1", c.p1, 3, 4}, {"P2", c.p2, 3, 4}};
  for (const auto& s : shapes) {
    if (auto p = CheckShape(s.key, s.m, s.rows, s.cols)) return p;
  }
  if (auto p = CheckDistortion("D1", c.d1)) return p;
  if (auto p = CheckDistortion("D2", c.d2)) return p;
  const cv::Mat p1 = ToDouble(c.p1);
  const cv::Mat p2 = ToDouble(c.p2);
  const auto focal_positive = [](const cv::Mat& k) {
    return k.at<double>(0, 0) > 0.0 && k.at<double>(1, 1) > 0.0;
  };
  if (!focal_positive(ToDouble(c.k1))) {
    return OptionProblem{"K1", "focal lengths K1[0,0] and K1[1,1] must be positive"};
  }
  if (!focal_positive(ToDouble(c.k2))) {
    return OptionProblem{"K2", "focal lengths K2[0,0] and K2[1,1] must be positive"};
  }
  if (!(p1.at<double>(0, 0) > 0.0) || !(p1.at<double>(1, 1) > 0.0)) {
    return OptionProblem{"P1", "focal lengths P1[0,0] and P1[1,1] must be positive"};
  }
  if (p1.at<double>(0, 3) != 0.0 || p1.at<double>(1, 3) != 0.0) {
    return OptionProblem{"P1", "P1[0,3] and P1[1,3] must be 0 (the left camera is the reference)"};
  }
  if (!(p2.at<double>(0, 3) < 0.0)) {
    return OptionProblem{"P2", "P2[0,3] = -f * B must be negative (right camera to the right)"};
  }
  if (std::abs(p2.at<double>(1, 3)) > 1e-9 * std::abs(p2.at<double>(0, 3))) {
    return OptionProblem{"P2", "P2[1,3] must be 0: only horizontal stereo pairs are supported"};
  }
  const int same[][2] = {{0, 0}, {1, 1}, {0, 2}, {1, 2}};
  for (const auto& rc : same) {
    if (std::abs(p1.at<double>(rc[0], rc[1]) - p2.at<double>(rc[0], rc[1])) >
        kIntrinsicsTolerancePx) {
      return OptionProblem{
          "P2", "rectified intrinsics differ from P1 at [" + std::to_string(rc[0]) + "," +
                    std::to_string(rc[1]) +
                    "]; rectify with equal principal points (CALIB_ZERO_DISPARITY)"};
    }
  }
  return std::nullopt;
}

geometry::StereoCamera RectifiedCamera(const StereoCalibration& c) {
  const cv::Mat p1 = ToDouble(c.p1);
  const cv::Mat p2 = ToDouble(c.p2);
  geometry::StereoCamera camera;
  camera.focal_px = p1.at<double>(0, 0);
  camera.cx_px = p1.at<double>(0, 2);
  camera.cy_px = p1.at<double>(1, 2);
  camera.baseline_m = -p2.at<double>(0, 3) / p2.at<double>(0, 0);
  camera.width = c.image_size.width;
  camera.height = c.image_size.height;
  return camera;
}

StereoCalibration LoadOpenCvStereoCalibration(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw CalibrationError(path + ": no such calibration file");
  }
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) {
      throw CalibrationError(path + ": cannot be opened as an OpenCV calibration file");
    }
  } catch (const cv::Exception& e) {
    throw CalibrationError(path + ": not a valid OpenCV FileStorage file: " + e.what());
  }
  const auto read_matrix = [&](const std::vector<std::string>& names, bool required) {
    for (const auto& name : names) {
      const cv::FileNode node = fs[name];
      if (node.empty() || node.isNone()) continue;
      cv::Mat m;
      try {
        node >> m;
      } catch (const cv::Exception& e) {
        throw CalibrationError(path + ": " + name + ": not a matrix: " + e.what());
      }
      if (m.empty() && required) throw CalibrationError(path + ": " + name + ": empty matrix");
      return ToDouble(m);
    }
    if (required) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : " or ") + n;
      throw CalibrationError(path + ": " + list + ": missing (required)");
    }
    return cv::Mat();
  };

  StereoCalibration c;
  c.k1 = read_matrix({"K1", "M1"}, true);
  c.d1 = read_matrix({"D1"}, false);
  c.r1 = read_matrix({"R1"}, true);
  c.p1 = read_matrix({"P1"}, true);
  c.k2 = read_matrix({"K2", "M2"}, true);
  c.d2 = read_matrix({"D2"}, false);
  c.r2 = read_matrix({"R2"}, true);
  c.p2 = read_matrix({"P2"}, true);

  const cv::FileNode width = fs["image_width"];
  const cv::FileNode height = fs["image_height"];
  const cv::FileNode size = fs["image_size"];
  if (width.isInt() && height.isInt()) {
    c.image_size = cv::Size(static_cast<int>(width), static_cast<int>(height));
  } else if (size.isSeq() && size.size() == 2 && size[0].isInt() && size[1].isInt()) {
    c.image_size = cv::Size(static_cast<int>(size[0]), static_cast<int>(size[1]));
  } else {
    throw CalibrationError(path +
                           ": image_width and image_height (integers), or image_size "
                           "([width, height]): missing (required)");
  }
  if (const auto problem = FindCalibrationProblem(c)) {
    throw CalibrationError(path + ": " + problem->ToString());
  }
  return c;
}

Rectifier::Rectifier(const StereoCalibration& calibration) {
  if (const auto problem = FindCalibrationProblem(calibration)) {
    throw std::invalid_argument("stereo calibration " + problem->ToString());
  }
  calibration_.image_size = calibration.image_size;
  calibration_.k1 = ToDouble(calibration.k1);
  calibration_.k2 = ToDouble(calibration.k2);
  calibration_.d1 = ToDouble(calibration.d1);
  calibration_.d2 = ToDouble(calibration.d2);
  calibration_.r1 = ToDouble(calibration.r1);
  calibration_.r2 = ToDouble(calibration.r2);
  calibration_.p1 = ToDouble(calibration.p1);
  calibration_.p2 = ToDouble(calibration.p2);
  camera_ = RectifiedCamera(calibration_);
  // Fixed-point maps: faster remapping and exact at integer positions.
  const StereoCalibration& c = calibration_;
  cv::initUndistortRectifyMap(c.k1, c.d1, c.r1, c.p1, c.image_size, CV_16SC2, left_map_xy_,
                              left_map_fraction_);
  cv::initUndistortRectifyMap(c.k2, c.d2, c.r2, c.p2, c.image_size, CV_16SC2, right_map_xy_,
                              right_map_fraction_);
}

void Rectifier::Rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat* left_rect,
                        cv::Mat* right_rect) const {
  const cv::Size expected = calibration_.image_size;
  if (left.size() != expected || right.size() != expected) {
    throw std::invalid_argument("rectifier: images are " + std::to_string(left.cols) + "x" +
                                std::to_string(left.rows) + " and " + std::to_string(right.cols) +
                                "x" + std::to_string(right.rows) + ", the calibration is for " +
                                std::to_string(expected.width) + "x" +
                                std::to_string(expected.height));
  }
  cv::remap(left, *left_rect, left_map_xy_, left_map_fraction_, cv::INTER_LINEAR,
            cv::BORDER_CONSTANT, cv::Scalar());
  cv::remap(right, *right_rect, right_map_xy_, right_map_fraction_, cv::INTER_LINEAR,
            cv::BORDER_CONSTANT, cv::Scalar());
}

}  // namespace xhmap::stereo
