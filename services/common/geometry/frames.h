#ifndef XHMAP_GEOMETRY_FRAMES_H_
#define XHMAP_GEOMETRY_FRAMES_H_

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "services/common/geometry/stereo_camera.h"

// Coordinate frames as ROS names them, shared by every producer and consumer
// of a frame id. base_link and camera_link follow REP-103 (x forward, y left,
// z up); an optical frame has z forward, x right, y down.
namespace xhmap::geometry {

// Default frame ids. The tree is base_link -> camera_link ->
// camera_left_optical_frame (published by the camera service on
// rt/tf_static); imu_link is the frame id of the tilt service's Imu.
inline constexpr const char* kBaseFrame = "base_link";
inline constexpr const char* kCameraFrame = "camera_link";
inline constexpr const char* kLeftOpticalFrame = "camera_left_optical_frame";
inline constexpr const char* kImuFrame = "imu_link";

// Why 'frame_id' is not a frame id tf2 and ROS tools accept, or "" when it
// is: one or more '/'-separated tokens of letters, digits and '_', none empty
// and none starting with a digit. A leading '/' is refused (tf2 rejects it).
std::string FrameIdProblem(const std::string& frame_id);

// A rigid transform as tf2 publishes it: 'rotation' maps vectors of the child
// frame into the parent frame, 'translation' is the child's origin in the
// parent frame [m].
struct RigidTransform {
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

// base_link -> camera_link for a camera mounted as 'mounting' says: the
// origin at the left optical centre, 'height_m' above the base_link origin
// on the floor, rotated Ry(pitch) * Rx(roll) (positive pitch: the optical
// axis dips toward the floor).
RigidTransform BaseToCameraLink(const CameraMounting& mounting);

// camera_link -> its optical frame (REP-103): the same origin, optical z
// along x, optical x along -y, optical y along -z; as a quaternion
// (x, y, z, w) = (-0.5, 0.5, -0.5, 0.5).
RigidTransform CameraLinkToOptical();

// Rotation taking vectors of the left optical frame into base_link: the two
// transforms above composed.
Eigen::Matrix3d OpticalToBaseRotation(const CameraMounting& mounting);

}  // namespace xhmap::geometry

#endif  // XHMAP_GEOMETRY_FRAMES_H_
