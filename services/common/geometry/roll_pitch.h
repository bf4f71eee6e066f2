#ifndef XHMAP_GEOMETRY_ROLL_PITCH_H_
#define XHMAP_GEOMETRY_ROLL_PITCH_H_

namespace xhmap::geometry {

// Roll and pitch of a frame, e.g. of the camera rig relative to the floor,
// with the conventions of CameraMounting (stereo_camera.h): roll
// right-handed about x (positive: left side up), pitch right-handed about y
// (positive: nose down).
struct RollPitch {
  double roll_rad = 0.0;   // [rad]
  double pitch_rad = 0.0;  // [rad]
};

}  // namespace xhmap::geometry

#endif  // XHMAP_GEOMETRY_ROLL_PITCH_H_
