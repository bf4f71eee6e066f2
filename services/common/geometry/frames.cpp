#include "services/common/geometry/frames.h"

#include <cctype>

namespace xhmap::geometry {

std::string FrameIdProblem(const std::string& frame_id) {
  if (frame_id.empty()) return "expected a non-empty frame id";
  if (frame_id.front() == '/') return "expected no leading '/' (tf2 refuses it)";
  bool token_start = true;
  for (const char c : frame_id) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '/') {
      if (token_start) return "expected no empty name between '/'";
      token_start = true;
      continue;
    }
    if (!std::isalnum(u) && c != '_') {
      return std::string("expected letters, digits, '_' and '/' only, not '") + c + "'";
    }
    if (token_start && std::isdigit(u)) return "expected each name to start with a letter or '_'";
    token_start = false;
  }
  if (token_start) return "expected no trailing '/'";
  return "";
}

RigidTransform BaseToCameraLink(const CameraMounting& mounting) {
  RigidTransform t;
  t.translation_m = Eigen::Vector3d(0.0, 0.0, mounting.height_m);
  t.rotation = Eigen::AngleAxisd(mounting.pitch_rad, Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(mounting.roll_rad, Eigen::Vector3d::UnitX());
  return t;
}

RigidTransform CameraLinkToOptical() {
  RigidTransform t;
  // (w, x, y, z): the rotation whose matrix has as columns optical x, y, z
  // in camera_link, (0, -1, 0), (0, 0, -1), (1, 0, 0); w kept positive.
  t.rotation = Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5);
  return t;
}

Eigen::Matrix3d OpticalToBaseRotation(const CameraMounting& mounting) {
  return (BaseToCameraLink(mounting).rotation * CameraLinkToOptical().rotation).toRotationMatrix();
}

}  // namespace xhmap::geometry
