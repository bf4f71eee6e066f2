#include "services/common/geometry/orientation.h"

#include <cmath>

#include "services/common/geometry/angles.h"

namespace xhmap::geometry {

double WrapAngle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

Eigen::Matrix3d RotationFromRollPitchYaw(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Quaterniond OrientationFromRollPitch(double roll_rad, double pitch_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()));
}

RollPitch RollPitchFromUp(const Eigen::Vector3d& up) {
  RollPitch rp;
  rp.roll_rad = WrapAngle(std::atan2(up.y(), up.z()));
  rp.pitch_rad = std::atan2(-up.x(), std::hypot(up.y(), up.z()));
  return rp;
}

OrientationStatus RollPitchFromOrientation(const Eigen::Quaterniond& q, RollPitch* out) {
  if (!q.coeffs().allFinite()) return OrientationStatus::kNonFinite;
  const double norm = q.norm();
  if (!std::isfinite(norm)) return OrientationStatus::kNonFinite;
  if (norm < kMinQuaternionNorm) return OrientationStatus::kDegenerate;
  // R maps body vectors to the world; world "up" in the body is R^T e_z, the
  // last row of R, which yaw (a rotation about world z) leaves unchanged.
  const Eigen::Matrix3d r = Eigen::Quaterniond(q.coeffs() / norm).toRotationMatrix();
  *out = RollPitchFromUp(r.row(2).transpose());
  return OrientationStatus::kOk;
}

}  // namespace xhmap::geometry
