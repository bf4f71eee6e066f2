#ifndef XHMAP_TILT_ACCEL_TILT_H_
#define XHMAP_TILT_ACCEL_TILT_H_

#include <Eigen/Core>

#include "services/common/geometry/orientation.h"
#include "services/common/geometry/roll_pitch.h"
#include "services/tilt/core/tilt_sample.h"

// Roll and pitch from an accelerometer at rest, and back. The orientation
// maths shared with other services (quaternions, wrapping, rotations) is in
// services/common/geometry/orientation.h.
namespace xhmap::tilt {

// Specific forces with a norm below this [m/s^2] give no gravity direction.
constexpr double kMinAccelNorm_mps2 = 0.1;

// The specific force [m/s^2] a resting accelerometer aligned with a frame of
// the given roll and pitch measures: g * (-sin p, sin r cos p, cos r cos p).
Eigen::Vector3d AccelFromRollPitch(double roll_rad, double pitch_rad,
                                   double gravity_mps2 = kStandardGravity_mps2);

// Roll and pitch from a specific force measured at rest [m/s^2]:
// roll = atan2(a_y, a_z), pitch = atan2(-a_x, sqrt(a_y^2 + a_z^2)).
// Returns kNonFinite, or kDegenerate when |a| < kMinAccelNorm_mps2, and
// leaves 'out' untouched then.
SampleStatus RollPitchFromAccel(const Eigen::Vector3d& accel_mps2, geometry::RollPitch* out);

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_ACCEL_TILT_H_
