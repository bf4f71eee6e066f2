#ifndef XHMAP_GEOMETRY_ORIENTATION_H_
#define XHMAP_GEOMETRY_ORIENTATION_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "services/common/geometry/roll_pitch.h"

namespace xhmap::geometry {

// Why a quaternion or vector gives no orientation.
enum class OrientationStatus {
  kOk,
  kNonFinite,   // NaN or infinity in a value, or a norm that overflows
  kDegenerate,  // norm too small to define a direction
};

// Quaternions with a norm below this are refused as not normalisable.
inline constexpr double kMinQuaternionNorm = 1e-6;

// Wraps an angle to (-pi, pi] [rad].
double WrapAngle(double angle_rad);

// R = Rz(yaw) * Ry(pitch) * Rx(roll): the rotation of a frame given by fixed
// axis roll, pitch, yaw (URDF "rpy", tf2 setRPY). It maps vectors expressed
// in the rotated frame into the reference frame.
Eigen::Matrix3d RotationFromRollPitchYaw(double roll_rad, double pitch_rad, double yaw_rad);

// Orientation of the body in a gravity-aligned frame with yaw 0, as a
// sensor_msgs/Imu orientation: q = Ry(pitch) * Rx(roll).
Eigen::Quaterniond OrientationFromRollPitch(double roll_rad, double pitch_rad);

// Roll and pitch from any vector pointing "up" in the body (not necessarily
// unit length, not zero), i.e. from the last row of the body-to-world
// rotation: roll = atan2(up_y, up_z), pitch = atan2(-up_x, hypot(up_y, up_z)),
// roll wrapped to (-pi, pi].
RollPitch RollPitchFromUp(const Eigen::Vector3d& up);

// Roll and pitch of an orientation, e.g. of a received sensor_msgs/Imu. The
// quaternion is normalised first; its yaw does not matter (in the Z-Y-X
// decomposition roll and pitch depend only on where "up" is in the body).
// Returns kNonFinite or kDegenerate (norm below kMinQuaternionNorm) and
// leaves 'out' untouched when q cannot be used.
OrientationStatus RollPitchFromOrientation(const Eigen::Quaterniond& q, RollPitch* out);

}  // namespace xhmap::geometry

#endif  // XHMAP_GEOMETRY_ORIENTATION_H_
