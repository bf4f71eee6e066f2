#ifndef XHMAP_TILT_ORIENTATION_H_
#define XHMAP_TILT_ORIENTATION_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "services/tilt/core/tilt_sample.h"

namespace xhmap::tilt {

// Roll and pitch of a frame (conventions in tilt_sample.h).
struct RollPitch {
  double roll_rad = 0.0;   // [rad]
  double pitch_rad = 0.0;  // [rad]
};

// Quaternions with a norm below this are refused as not normalisable.
constexpr double kMinQuaternionNorm = 1e-6;
// Specific forces with a norm below this [m/s^2] give no gravity direction.
constexpr double kMinAccelNorm_mps2 = 0.1;

// Wraps an angle to (-pi, pi] [rad].
double WrapAngle(double angle_rad);

// R = Rz(yaw) * Ry(pitch) * Rx(roll): the rotation of a frame given by fixed
// axis roll, pitch, yaw (URDF "rpy", tf2 setRPY). It maps vectors expressed
// in the rotated frame into the reference frame.
Eigen::Matrix3d RotationFromRollPitchYaw(double roll_rad, double pitch_rad, double yaw_rad);

// Orientation of the body in a gravity-aligned frame with yaw 0, as a
// sensor_msgs/Imu orientation: q = Ry(pitch) * Rx(roll).
Eigen::Quaterniond OrientationFromRollPitch(double roll_rad, double pitch_rad);

// Roll and pitch of an orientation, e.g. of a received sensor_msgs/Imu. The
// quaternion is normalised first; its yaw does not matter (in the Z-Y-X
// decomposition roll and pitch depend only on where "up" is in the body).
// Returns kNonFinite or kDegenerate (norm below kMinQuaternionNorm) and
// leaves 'out' untouched when q cannot be used.
SampleStatus RollPitchFromOrientation(const Eigen::Quaterniond& q, RollPitch* out);

// The specific force [m/s^2] a resting accelerometer aligned with a frame of
// the given roll and pitch measures: g * (-sin p, sin r cos p, cos r cos p).
Eigen::Vector3d AccelFromRollPitch(double roll_rad, double pitch_rad,
                                   double gravity_mps2 = kStandardGravity_mps2);

// Roll and pitch from a specific force measured at rest [m/s^2]:
// roll = atan2(a_y, a_z), pitch = atan2(-a_x, sqrt(a_y^2 + a_z^2)).
// Returns kNonFinite, or kDegenerate when |a| < kMinAccelNorm_mps2.
SampleStatus RollPitchFromAccel(const Eigen::Vector3d& accel_mps2, RollPitch* out);

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_ORIENTATION_H_
