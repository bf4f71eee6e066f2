#include "services/common/geometry/frames.h"

#include <gtest/gtest.h>

#include "services/common/geometry/angles.h"

namespace xhmap::geometry {
namespace {

constexpr double kPrecision = 1e-12;

TEST(FrameIdTest, DefaultNamesAreValid) {
  for (const char* name : {kBaseFrame, kCameraFrame, kLeftOpticalFrame, kImuFrame}) {
    EXPECT_EQ(FrameIdProblem(name), "") << name;
  }
  EXPECT_EQ(FrameIdProblem("robot1/base_link"), "");
  EXPECT_EQ(FrameIdProblem("_x"), "");
  EXPECT_EQ(FrameIdProblem("a"), "");
}

TEST(FrameIdTest, RefusesWhatTf2AndRosNamesRefuse) {
  EXPECT_NE(FrameIdProblem("").find("non-empty"), std::string::npos);
  EXPECT_NE(FrameIdProblem("/base_link").find("leading '/'"), std::string::npos);
  EXPECT_NE(FrameIdProblem("base_link/").find("trailing '/'"), std::string::npos);
  EXPECT_NE(FrameIdProblem("robot1//base").find("empty name"), std::string::npos);
  EXPECT_NE(FrameIdProblem("base link").find("not ' '"), std::string::npos);
  EXPECT_NE(FrameIdProblem("base-link").find("not '-'"), std::string::npos);
  EXPECT_NE(FrameIdProblem("1base").find("start with a letter"), std::string::npos);
  EXPECT_NE(FrameIdProblem("robot/2base").find("start with a letter"), std::string::npos);
}

TEST(FramesTest, OpticalQuaternionIsTheRep103One) {
  const Eigen::Quaterniond q = CameraLinkToOptical().rotation;
  // tf2's quaternion for rpy (-pi/2, 0, -pi/2).
  EXPECT_NEAR(q.x(), -0.5, kPrecision);
  EXPECT_NEAR(q.y(), 0.5, kPrecision);
  EXPECT_NEAR(q.z(), -0.5, kPrecision);
  EXPECT_NEAR(q.w(), 0.5, kPrecision);
  const Eigen::Quaterniond rpy = Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitX());
  EXPECT_TRUE(q.isApprox(rpy, kPrecision));
  EXPECT_TRUE(CameraLinkToOptical().translation_m.isZero());
  // Optical z forward, x right, y down in camera_link (x forward, y left, z up).
  EXPECT_TRUE((q * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX(), kPrecision));
  EXPECT_TRUE((q * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY(), kPrecision));
  EXPECT_TRUE((q * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ(), kPrecision));
}

TEST(FramesTest, CameraLinkSitsAtTheMountingHeight) {
  const RigidTransform t = BaseToCameraLink({0.6, 0.0, 0.0});
  EXPECT_TRUE(t.translation_m.isApprox(Eigen::Vector3d(0.0, 0.0, 0.6), kPrecision));
  EXPECT_TRUE(t.rotation.isApprox(Eigen::Quaterniond::Identity(), kPrecision));
}

TEST(FramesTest, PositivePitchTiltsTheOpticalAxisDown) {
  const double pitch = 0.1;
  const Eigen::Vector3d axis = OpticalToBaseRotation({0.6, pitch, 0.0}) * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(axis.x(), std::cos(pitch), kPrecision);
  EXPECT_NEAR(axis.y(), 0.0, kPrecision);
  EXPECT_NEAR(axis.z(), -std::sin(pitch), kPrecision);
  // A rotation about +y by the pitch: (0, sin(p/2), 0, cos(p/2)).
  const Eigen::Quaterniond q = BaseToCameraLink({0.6, pitch, 0.0}).rotation;
  EXPECT_NEAR(q.x(), 0.0, kPrecision);
  EXPECT_NEAR(q.y(), std::sin(pitch / 2), kPrecision);
  EXPECT_NEAR(q.z(), 0.0, kPrecision);
  EXPECT_NEAR(q.w(), std::cos(pitch / 2), kPrecision);
}

TEST(FramesTest, PositiveRollLiftsTheLeftSide) {
  const double roll = 4.0 * kRadPerDeg;
  // camera_link's y (left) gets a positive z component.
  const Eigen::Vector3d left =
      BaseToCameraLink({0.6, 0.0, roll}).rotation * Eigen::Vector3d::UnitY();
  EXPECT_NEAR(left.z(), std::sin(roll), kPrecision);
  // Roll is about the optical axis: that axis stays forward.
  const Eigen::Vector3d axis = OpticalToBaseRotation({0.6, 0.0, roll}) * Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(axis.isApprox(Eigen::Vector3d::UnitX(), kPrecision));
}

}  // namespace
}  // namespace xhmap::geometry
