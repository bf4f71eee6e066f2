#include "services/camera/stereo/camera_info.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace xhmap::stereo {
namespace {

constexpr double kPrecision = 1e-9;

// A pinhole camera of the demo size without distortion; 'tx' is P(0, 3)
// (-f B for the right camera).
CameraInfo Pinhole(double tx) {
  CameraInfo info;
  info.image_size = cv::Size(640, 480);
  info.k = (cv::Mat_<double>(3, 3) << 470.0, 0.0, 318.0, 0.0, 470.0, 240.0, 0.0, 0.0, 1.0);
  info.d = cv::Mat(1, 0, CV_64FC1);
  info.r = cv::Mat::eye(3, 3, CV_64FC1);
  info.p =
      (cv::Mat_<double>(3, 4) << 470.0, 0.0, 318.0, tx, 0.0, 470.0, 240.0, 0.0, 0.0, 0.0, 1.0, 0.0);
  return info;
}

TEST(CameraInfoTest, PairCombinesIntoACalibration) {
  const StereoCalibration c = StereoCalibrationFromCameraInfo(Pinhole(0.0), Pinhole(-470.0 * 0.12));
  EXPECT_EQ(c.image_size, cv::Size(640, 480));
  EXPECT_TRUE(c.d1.empty());  // no coefficients: no distortion
  EXPECT_NEAR(c.p2.at<double>(0, 3), -470.0 * 0.12, kPrecision);
  EXPECT_NEAR(RectifiedCamera(c).baseline_m, 0.12, kPrecision);
}

TEST(CameraInfoTest, PairOfDifferentSizesIsRefused) {
  CameraInfo right = Pinhole(-470.0 * 0.12);
  right.image_size = cv::Size(320, 240);
  EXPECT_THROW(StereoCalibrationFromCameraInfo(Pinhole(0.0), right), std::invalid_argument);
  // Both on the left: no baseline.
  EXPECT_THROW(StereoCalibrationFromCameraInfo(Pinhole(0.0), Pinhole(0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace xhmap::stereo
