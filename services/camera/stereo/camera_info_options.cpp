#include "services/camera/stereo/camera_info_options.h"

#include <stdexcept>
#include <vector>

namespace xhmap::stereo {
namespace {

using config::Dictionary;
using config::Range;

// A {rows, cols, data} matrix. 'rows' and 'cols' must equal the expected
// shape, except that cols < 0 accepts any column count.
cv::Mat ReadMatrix(const Dictionary& parent, const std::string& key, int rows, int cols) {
  const Dictionary m = parent.GetDictionary(key);
  const int got_rows = m.GetInt("rows", Range<int>{0, 64});
  const int got_cols = m.GetInt("cols", Range<int>{0, 64});
  if (got_rows != rows) {
    throw m.Error("rows", "got " + std::to_string(got_rows) + ", expected " + std::to_string(rows));
  }
  if (cols >= 0 && got_cols != cols) {
    throw m.Error("cols", "got " + std::to_string(got_cols) + ", expected " + std::to_string(cols));
  }
  const std::size_t count = static_cast<std::size_t>(got_rows) * static_cast<std::size_t>(got_cols);
  // A 0-length list cannot be asked for with GetDoubleList's 'size' (0 = any).
  const std::vector<double> data = m.GetDoubleList("data", 0);
  if (data.size() != count) {
    throw m.Error("data", "got " + std::to_string(data.size()) +
                              " numbers, expected rows * cols = " + std::to_string(count));
  }
  cv::Mat out(got_rows, got_cols, CV_64FC1);
  for (std::size_t i = 0; i < count; ++i) out.at<double>(static_cast<int>(i)) = data[i];
  return out;
}

}  // namespace

CameraInfo CreateCameraInfo(const Dictionary& d) {
  CameraInfo info;
  info.image_size.width = d.GetInt("image_width", Range<int>{1, 100000});
  info.image_size.height = d.GetInt("image_height", Range<int>{1, 100000});
  info.camera_name = d.GetString("camera_name", "");
  info.distortion_model =
      d.GetChoice("distortion_model", "plumb_bob", {"plumb_bob", "rational_polynomial"});
  info.k = ReadMatrix(d, "camera_matrix", 3, 3);
  info.d = ReadMatrix(d, "distortion_coefficients", 1, -1);
  const int expected = info.distortion_model == "plumb_bob" ? 5 : 8;
  if (info.d.cols != 0 && info.d.cols != expected) {
    throw d.Error("distortion_coefficients", "got " + std::to_string(info.d.cols) +
                                                 " coefficients, " + info.distortion_model +
                                                 " has " + std::to_string(expected));
  }
  info.r = ReadMatrix(d, "rectification_matrix", 3, 3);
  info.p = ReadMatrix(d, "projection_matrix", 3, 4);
  return info;
}

CameraInfo LoadCameraInfoFile(const std::string& path) {
  const Dictionary d = Dictionary::LoadFile(path);
  CameraInfo info = CreateCameraInfo(d);
  d.CheckAllKeysUsed();
  return info;
}

StereoCalibration LoadRosStereoCalibration(const std::string& left_path,
                                           const std::string& right_path) {
  const CameraInfo left = LoadCameraInfoFile(left_path);
  const CameraInfo right = LoadCameraInfoFile(right_path);
  try {
    return StereoCalibrationFromCameraInfo(left, right);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(left_path + " + " + right_path + ": " + e.what());
  }
}

}  // namespace xhmap::stereo
