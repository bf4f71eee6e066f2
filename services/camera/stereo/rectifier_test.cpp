#include "services/camera/stereo/rectifier.h"

#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "services/camera/stereo/stereo_test_util.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::stereo {
namespace {

constexpr double kPrecision = 1e-9;
// Centroid of a remapped Gaussian spot against the analytic point [px].
constexpr double kSpotTolerancePx = 0.1;

// An 8-bit image with a Gaussian spot (sigma 1.5 px) centred at 'p'.
cv::Mat Spot(cv::Size size, cv::Point2d p) {
  cv::Mat image(size, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const double r2 = (u - p.x) * (u - p.x) + (v - p.y) * (v - p.y);
      image.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(250.0 * std::exp(-r2 / 4.5));
    }
  }
  return image;
}

cv::Point2d Centroid(const cv::Mat& image) {
  const cv::Moments m = cv::moments(image, false);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

// A calibration with rotated rectification and different rectified
// intrinsics, no distortion.
StereoCalibration RotatedCalibration() {
  StereoCalibration c;
  c.image_size = {640, 480};
  c.k1 = (cv::Mat_<double>(3, 3) << 500, 0, 322, 0, 505, 236, 0, 0, 1);
  c.k2 = (cv::Mat_<double>(3, 3) << 498, 0, 318, 0, 503, 243, 0, 0, 1);
  cv::Rodrigues(cv::Vec3d(0.01, -0.03, 0.02), c.r1);
  cv::Rodrigues(cv::Vec3d(-0.005, 0.02, -0.01), c.r2);
  c.p1 = (cv::Mat_<double>(3, 4) << 520, 0, 310, 0, 0, 520, 250, 0, 0, 0, 1, 0);
  c.p2 = (cv::Mat_<double>(3, 4) << 520, 0, 310, -520 * 0.12, 0, 520, 250, 0, 0, 0, 1, 0);
  return c;
}

// Rectified pixel of a raw pixel for a camera without distortion:
// P[:, :3] * R * K^-1 * raw.
cv::Point2d RectifiedOf(const cv::Mat& k, const cv::Mat& r, const cv::Mat& p, cv::Point2d raw) {
  const cv::Mat h =
      p(cv::Rect(0, 0, 3, 3)) * r * k.inv() * (cv::Mat_<double>(3, 1) << raw.x, raw.y, 1);
  return {h.at<double>(0) / h.at<double>(2), h.at<double>(1) / h.at<double>(2)};
}

// Raw pixel of a rectified pixel through the plumb-bob model (k1, k2, p1, p2, k3).
cv::Point2d RawOf(const cv::Mat& k, const cv::Mat& d, const cv::Mat& r, const cv::Mat& p,
                  cv::Point2d rect) {
  const cv::Mat ray =
      r.t() * p(cv::Rect(0, 0, 3, 3)).inv() * (cv::Mat_<double>(3, 1) << rect.x, rect.y, 1);
  const double x = ray.at<double>(0) / ray.at<double>(2);
  const double y = ray.at<double>(1) / ray.at<double>(2);
  const double k1 = d.at<double>(0), k2 = d.at<double>(1), p1 = d.at<double>(2),
               p2 = d.at<double>(3), k3 = d.at<double>(4);
  const double r2 = x * x + y * y;
  const double radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  return {k.at<double>(0, 0) * xd + k.at<double>(0, 2),
          k.at<double>(1, 1) * yd + k.at<double>(1, 2)};
}

// A left and a right point of one stereo pair.
struct PointPair {
  cv::Point2d left;
  cv::Point2d right;
};

// Rectifies a pair of one-spot images with the spots at 'raw' and expects
// the spots' centroids at 'rectified'.
void ExpectSpotsRectifiedTo(const Rectifier& rectifier, cv::Size size, const PointPair& raw,
                            const PointPair& rectified) {
  cv::Mat left_rect, right_rect;
  rectifier.Rectify(Spot(size, raw.left), Spot(size, raw.right), &left_rect, &right_rect);
  const cv::Point2d left_found = Centroid(left_rect);
  const cv::Point2d right_found = Centroid(right_rect);
  EXPECT_NEAR(left_found.x, rectified.left.x, kSpotTolerancePx);
  EXPECT_NEAR(left_found.y, rectified.left.y, kSpotTolerancePx);
  EXPECT_NEAR(right_found.x, rectified.right.x, kSpotTolerancePx);
  EXPECT_NEAR(right_found.y, rectified.right.y, kSpotTolerancePx);
}

TEST(RectifierTest, IdentityCalibrationLeavesImagesUnchanged) {
  const geometry::StereoCamera camera;
  const Rectifier rectifier(IdentityCalibration(camera));
  const cv::Mat left = testing::RandomImage({640, 480}, 1);
  const cv::Mat right = testing::RandomImage({640, 480}, 2);
  cv::Mat left_rect, right_rect;
  rectifier.Rectify(left, right, &left_rect, &right_rect);
  EXPECT_EQ(cv::norm(left, left_rect, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(right, right_rect, cv::NORM_INF), 0.0);
}

TEST(RectifierTest, RectifiedCameraComesFromTheProjections) {
  const geometry::StereoCamera c = RectifiedCamera(RotatedCalibration());
  EXPECT_NEAR(c.focal_px, 520.0, kPrecision);
  EXPECT_NEAR(c.cx_px, 310.0, kPrecision);
  EXPECT_NEAR(c.cy_px, 250.0, kPrecision);
  EXPECT_NEAR(c.baseline_m, 0.12, kPrecision);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  const Rectifier rectifier(RotatedCalibration());
  EXPECT_NEAR(rectifier.camera().baseline_m, 0.12, kPrecision);
}

TEST(RectifierTest, MapsRawPointsThroughTheRectifyingHomography) {
  const StereoCalibration c = RotatedCalibration();
  const Rectifier rectifier(c);
  for (const cv::Point2d raw :
       {cv::Point2d(320, 240), cv::Point2d(100.3, 80.7), cv::Point2d(540.5, 400.2)}) {
    SCOPED_TRACE(raw);
    ExpectSpotsRectifiedTo(
        rectifier, c.image_size, {raw, raw},
        {RectifiedOf(c.k1, c.r1, c.p1, raw), RectifiedOf(c.k2, c.r2, c.p2, raw)});
  }
}

TEST(RectifierTest, UndoesLensDistortion) {
  StereoCalibration c = RotatedCalibration();
  c.d1 = (cv::Mat_<double>(1, 5) << -0.25, 0.08, 0.001, -0.0015, 0.0);
  c.d2 = (cv::Mat_<double>(1, 5) << -0.22, 0.05, -0.0008, 0.001, 0.0);
  const Rectifier rectifier(c);
  for (const cv::Point2d rect :
       {cv::Point2d(310, 250), cv::Point2d(90.0, 60.5), cv::Point2d(560.25, 420.75)}) {
    SCOPED_TRACE(rect);
    ExpectSpotsRectifiedTo(
        rectifier, c.image_size,
        {RawOf(c.k1, c.d1, c.r1, c.p1, rect), RawOf(c.k2, c.d2, c.r2, c.p2, rect)}, {rect, rect});
  }
}

TEST(RectifierTest, RejectsWrongImageSize) {
  const Rectifier rectifier(IdentityCalibration(geometry::StereoCamera{}));
  cv::Mat a, b;
  EXPECT_THROW(rectifier.Rectify(cv::Mat(240, 320, CV_8UC1), cv::Mat(240, 320, CV_8UC1), &a, &b),
               std::invalid_argument);
}

TEST(CalibrationProblemTest, NamesTheBrokenMatrix) {
  const auto key_of = [](const StereoCalibration& c) {
    const auto p = FindCalibrationProblem(c);
    return p ? p->key : std::string();
  };
  EXPECT_EQ(key_of(RotatedCalibration()), "");
  StereoCalibration c = RotatedCalibration();
  c.p2.at<double>(0, 3) = 30.0;  // right camera on the left
  EXPECT_EQ(key_of(c), "P2");
  c = RotatedCalibration();
  c.p2.at<double>(1, 3) = -40.0;  // vertical stereo
  EXPECT_EQ(key_of(c), "P2");
  c = RotatedCalibration();
  c.p2.at<double>(0, 2) = 300.0;  // principal points differ
  EXPECT_EQ(key_of(c), "P2");
  c = RotatedCalibration();
  c.k1 = cv::Mat::eye(2, 2, CV_64F);
  EXPECT_EQ(key_of(c), "K1");
  c = RotatedCalibration();
  c.d2 = cv::Mat::zeros(1, 3, CV_64F);
  EXPECT_EQ(key_of(c), "D2");
  c = RotatedCalibration();
  c.image_size = {0, 480};
  EXPECT_EQ(key_of(c), "image_size");
  EXPECT_THROW(Rectifier{c}, std::invalid_argument);
}

TEST(LoadOpenCvStereoCalibrationTest, ReadsWhatOpenCvWrites) {
  const xhmap::testing::TempDir dir("calibration");
  const StereoCalibration c = RotatedCalibration();
  {
    cv::FileStorage fs(dir.File("stereo.yaml"), cv::FileStorage::WRITE);
    fs << "image_size" << std::vector<int>{640, 480};
    fs << "M1" << c.k1 << "D1" << cv::Mat::zeros(1, 5, CV_64F) << "R1" << c.r1 << "P1" << c.p1;
    fs << "M2" << c.k2 << "D2" << cv::Mat::zeros(1, 5, CV_64F) << "R2" << c.r2 << "P2" << c.p2;
  }
  const StereoCalibration read = LoadOpenCvStereoCalibration(dir.File("stereo.yaml"));
  EXPECT_EQ(read.image_size, cv::Size(640, 480));
  EXPECT_NEAR(cv::norm(read.k1, c.k1, cv::NORM_INF), 0.0, kPrecision);
  EXPECT_NEAR(cv::norm(read.r2, c.r2, cv::NORM_INF), 0.0, kPrecision);
  EXPECT_NEAR(cv::norm(read.p2, c.p2, cv::NORM_INF), 0.0, kPrecision);
  EXPECT_EQ(read.d1.total(), 5u);
}

TEST(LoadOpenCvStereoCalibrationTest, ErrorsNameTheFileAndEntry) {
  const xhmap::testing::TempDir dir("calibration_bad");
  const StereoCalibration c = RotatedCalibration();
  {
    cv::FileStorage fs(dir.File("no_p2.yaml"), cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    fs << "K1" << c.k1 << "R1" << c.r1 << "P1" << c.p1 << "K2" << c.k2 << "R2" << c.r2;
  }
  try {
    LoadOpenCvStereoCalibration(dir.File("no_p2.yaml"));
    FAIL() << "expected a CalibrationError";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("no_p2.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("P2"), std::string::npos) << e.what();
  }
  {
    cv::FileStorage fs(dir.File("no_size.yaml"), cv::FileStorage::WRITE);
    fs << "K1" << c.k1 << "R1" << c.r1 << "P1" << c.p1;
    fs << "K2" << c.k2 << "R2" << c.r2 << "P2" << c.p2;
  }
  EXPECT_THROW(LoadOpenCvStereoCalibration(dir.File("no_size.yaml")), CalibrationError);
  EXPECT_THROW(LoadOpenCvStereoCalibration(dir.File("missing.yaml")), CalibrationError);
  std::ofstream(dir.File("garbage.yaml")) << "%YAML:1.0\n---\nK1: [unterminated\n";
  EXPECT_THROW(LoadOpenCvStereoCalibration(dir.File("garbage.yaml")), CalibrationError);
}

// The shipped example must be what cv::stereoRectify makes of its own K, D,
// R and T, for a 640x480 pair with a 0.12 m baseline.
TEST(LoadOpenCvStereoCalibrationTest, ShippedExampleIsConsistent) {
  const std::string source = testing::SourceDir();
  if (source.empty()) GTEST_SKIP() << "XHMAP_SOURCE_DIR is not set";
  const std::string path = source + "/config/calibration/stereo_example.yaml";
  const StereoCalibration c = LoadOpenCvStereoCalibration(path);
  EXPECT_EQ(c.image_size, cv::Size(640, 480));
  const geometry::StereoCamera camera = RectifiedCamera(c);
  EXPECT_NEAR(camera.baseline_m, 0.12, 1e-3);

  cv::FileStorage fs(path, cv::FileStorage::READ);
  cv::Mat r, t;
  fs["R"] >> r;
  fs["T"] >> t;
  ASSERT_FALSE(r.empty());
  ASSERT_FALSE(t.empty());
  cv::Mat r1, r2, p1, p2, q;
  cv::stereoRectify(c.k1, c.d1, c.k2, c.d2, c.image_size, r, t, r1, r2, p1, p2, q,
                    cv::CALIB_ZERO_DISPARITY, 0.0);
  constexpr double kMatrixTolerance = 1e-4;
  EXPECT_LT(cv::norm(r1, c.r1, cv::NORM_INF), kMatrixTolerance);
  EXPECT_LT(cv::norm(r2, c.r2, cv::NORM_INF), kMatrixTolerance);
  EXPECT_LT(cv::norm(p1, c.p1, cv::NORM_INF), 1e-2);
  EXPECT_LT(cv::norm(p2, c.p2, cv::NORM_INF), 1e-2);
}

}  // namespace
}  // namespace xhmap::stereo
