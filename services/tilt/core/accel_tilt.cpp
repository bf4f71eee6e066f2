#include "services/tilt/core/accel_tilt.h"

#include <cmath>

namespace xhmap::tilt {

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

SampleStatus RollPitchFromAccel(const Eigen::Vector3d& accel_mps2, geometry::RollPitch* out) {
  if (!accel_mps2.allFinite()) return SampleStatus::kNonFinite;
  if (accel_mps2.norm() < kMinAccelNorm_mps2) return SampleStatus::kDegenerate;
  *out = geometry::RollPitchFromUp(accel_mps2);
  return SampleStatus::kOk;
}

}  // namespace xhmap::tilt
