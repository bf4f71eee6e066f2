#include "services/obstacle/ukf/stereo_models.h"

#include <cmath>

#include <gtest/gtest.h>

namespace xhmap::ukf {
namespace {

constexpr double kPrecision = 1e-12;

geometry::StereoIntrinsics TestCamera() { return {500.0, 0.1, 320.0}; }

TEST(StereoModelsTest, MeasurementIsThales) {
  ConstantPositionMeasurement h;
  h.camera = TestCamera();
  StereoMeasurement y;
  // Z = 2 m, X = 0.4 m: d = 500 * 0.1 / 2 = 25, u = 500 * 0.4 / 2 + 320 = 420.
  ASSERT_TRUE(h(Eigen::Vector2d(2.0, 0.4), &y));
  EXPECT_NEAR(y[kDisparity], 25.0, kPrecision);
  EXPECT_NEAR(y[kColumn], 420.0, kPrecision);
  // The constant-velocity state orders X before Z.
  ConstantVelocityMeasurement hv;
  hv.camera = TestCamera();
  ASSERT_TRUE(hv(Eigen::Vector4d(0.4, 2.0, 9.0, 9.0), &y));
  EXPECT_NEAR(y[kDisparity], 25.0, kPrecision);
  EXPECT_NEAR(y[kColumn], 420.0, kPrecision);
}

TEST(StereoModelsTest, MeasurementRefusesDepthAtOrBehindCamera) {
  ConstantPositionMeasurement h;
  h.camera = TestCamera();
  StereoMeasurement y(-7.0, -7.0);
  EXPECT_FALSE(h(Eigen::Vector2d(0.0, 0.4), &y));
  EXPECT_FALSE(h(Eigen::Vector2d(-1.0, 0.4), &y));
  EXPECT_FALSE(h(Eigen::Vector2d(NAN, 0.4), &y));
  EXPECT_FALSE(h(Eigen::Vector2d(0.5e-3, 0.4), &y));
  EXPECT_TRUE(h(Eigen::Vector2d(1e-3, 0.4), &y));
  EXPECT_TRUE(y.allFinite());
}

TEST(StereoModelsTest, ConstantVelocityPropagation) {
  const Eigen::Vector4d next = ConstantVelocityModel{}(Eigen::Vector4d(1.0, 2.0, 0.5, -1.0), 0.2);
  EXPECT_NEAR(next[0], 1.1, kPrecision);
  EXPECT_NEAR(next[1], 1.8, kPrecision);
  EXPECT_NEAR(next[2], 0.5, kPrecision);
  EXPECT_NEAR(next[3], -1.0, kPrecision);
}

TEST(StereoModelsTest, ConstantVelocityProcessNoiseByHand) {
  // dt = 0.5, sigma_x = 2, sigma_z = 1: pp = dt^4 / 4 = 1/64, pv = dt^3 / 2 =
  // 1/16, vv = dt^2 = 1/4; scaled by 4 on the X axis.
  const Eigen::Matrix4d q = ConstantVelocityProcessNoise(0.5, 2.0, 1.0);
  Eigen::Matrix4d expected;
  expected << 4.0 / 64, 0, 4.0 / 16, 0,  //
      0, 1.0 / 64, 0, 1.0 / 16,          //
      4.0 / 16, 0, 1.0, 0,               //
      0, 1.0 / 16, 0, 0.25;
  EXPECT_NEAR((q - expected).norm(), 0.0, kPrecision);
}

TEST(StereoModelsTest, TriangulateInvertsMeasurement) {
  StereoPoint p;
  const Eigen::Matrix2d R = Eigen::Vector2d(0.25, 4.0).asDiagonal();
  ASSERT_TRUE(Triangulate(TestCamera(), StereoMeasurement(25.0, 420.0), R, &p));
  EXPECT_NEAR(p.z_m, 2.0, kPrecision);
  EXPECT_NEAR(p.x_m, 0.4, kPrecision);
  // J = [-Z/d, 0; -X/d, Z/f] = [-0.08, 0; -0.016, 0.004].
  // J R J^T = [0.0016, 0.00032; 0.00032, 0.000064 + 0.000064].
  EXPECT_NEAR(p.covariance(0, 0), 0.08 * 0.08 * 0.25, kPrecision);
  EXPECT_NEAR(p.covariance(0, 1), 0.08 * 0.016 * 0.25, kPrecision);
  EXPECT_NEAR(p.covariance(1, 0), p.covariance(0, 1), kPrecision);
  EXPECT_NEAR(p.covariance(1, 1), 0.016 * 0.016 * 0.25 + 0.004 * 0.004 * 4.0, kPrecision);
}

TEST(StereoModelsTest, TriangulateRefusesBadInput) {
  StereoPoint p;
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity();
  EXPECT_FALSE(Triangulate(TestCamera(), StereoMeasurement(0.0, 300.0), R, &p));
  EXPECT_FALSE(Triangulate(TestCamera(), StereoMeasurement(-3.0, 300.0), R, &p));
  EXPECT_FALSE(Triangulate(TestCamera(), StereoMeasurement(NAN, 300.0), R, &p));
  EXPECT_FALSE(Triangulate(TestCamera(), StereoMeasurement(10.0, INFINITY), R, &p));
  EXPECT_FALSE(Triangulate({0.0, 0.1, 320.0}, StereoMeasurement(10.0, 300.0), R, &p));
  EXPECT_FALSE(Triangulate({500.0, -0.1, 320.0}, StereoMeasurement(10.0, 300.0), R, &p));
  EXPECT_FALSE(Triangulate({500.0, 0.1, NAN}, StereoMeasurement(10.0, 300.0), R, &p));
}

TEST(StereoModelsTest, IntrinsicsFromStereoCamera) {
  geometry::StereoCamera camera;
  camera.focal_px = 700.0;
  camera.baseline_m = 0.5;
  camera.cx_px = 600.0;
  const geometry::StereoIntrinsics& k = camera;
  EXPECT_EQ(k.focal_px, 700.0);
  EXPECT_EQ(k.baseline_m, 0.5);
  EXPECT_EQ(k.cx_px, 600.0);
  EXPECT_TRUE(IsValid(k));
  EXPECT_FALSE(IsValid(geometry::StereoIntrinsics{0.0, 0.0, 0.0, 0.0}));
  EXPECT_FALSE(IsValid(geometry::StereoIntrinsics{INFINITY, 0.5, 0.0}));
}

}  // namespace
}  // namespace xhmap::ukf
