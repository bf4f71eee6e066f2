#include "services/tilt/core/orientation.h"

#include <cmath>

namespace xhmap::tilt {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Roll and pitch from any vector pointing "up" in the body (not necessarily
// unit length), i.e. from the last row of the body-to-world rotation.
RollPitch RollPitchFromUp(const Eigen::Vector3d& up) {
  RollPitch rp;
  rp.roll_rad = WrapAngle(std::atan2(up.y(), up.z()));
  rp.pitch_rad = std::atan2(-up.x(), std::hypot(up.y(), up.z()));
  return rp;
}

}  // namespace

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

SampleStatus RollPitchFromOrientation(const Eigen::Quaterniond& q, RollPitch* out) {
  if (!q.coeffs().allFinite()) return SampleStatus::kNonFinite;
  const double norm = q.norm();
  if (!std::isfinite(norm)) return SampleStatus::kNonFinite;
  if (norm < kMinQuaternionNorm) return SampleStatus::kDegenerate;
  // R maps body vectors to the world; world "up" in the body is R^T e_z, the
  // last row of R, which yaw (a rotation about world z) leaves unchanged.
  const Eigen::Matrix3d r = Eigen::Quaterniond(q.coeffs() / norm).toRotationMatrix();
  *out = RollPitchFromUp(r.row(2).transpose());
  return SampleStatus::kOk;
}

// Derivation. The body orientation is R = Ry(p) * Rx(r) (yaw 0), mapping body
// vectors into a world frame with z up. At rest an accelerometer measures the
// specific force f = a - g_vec = +g e_z in the world (the floor pushes up),
// i.e. in the body
//   f_b = R^T (0, 0, g) = Rx(-r) Ry(-p) (0, 0, g)
//       = Rx(-r) (-g sin p, 0, g cos p)
//       = g (-sin p, sin r cos p, cos r cos p).
// Checks against the conventions: nose down (p > 0) turns body x toward the
// floor, so "up" has a negative x component: f_x = -g sin p < 0. Left side
// up (r > 0) turns body y toward the sky: f_y = g sin r cos p > 0.
// Inverting with cos p >= 0 (pitch in [-pi/2, pi/2]):
//   roll = atan2(f_y, f_z), pitch = atan2(-f_x, sqrt(f_y^2 + f_z^2)).
Eigen::Vector3d AccelFromRollPitch(double roll_rad, double pitch_rad, double gravity_mps2) {
  const double cp = std::cos(pitch_rad);
  return gravity_mps2 *
         Eigen::Vector3d(-std::sin(pitch_rad), std::sin(roll_rad) * cp, std::cos(roll_rad) * cp);
}

SampleStatus RollPitchFromAccel(const Eigen::Vector3d& accel_mps2, RollPitch* out) {
  if (!accel_mps2.allFinite()) return SampleStatus::kNonFinite;
  if (accel_mps2.norm() < kMinAccelNorm_mps2) return SampleStatus::kDegenerate;
  *out = RollPitchFromUp(accel_mps2);
  return SampleStatus::kOk;
}

}  // namespace xhmap::tilt
