#ifndef XHMAP_SCENE_SCENE_H_
#define XHMAP_SCENE_SCENE_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "services/common/geometry/frames.h"
#include "services/common/geometry/stereo_camera.h"

namespace xhmap::scene {

// Positions and sizes are in base_link (REP-103: x forward, y left, z up),
// origin on the floor below the camera. Obstacles stand on the floor (z = 0)
// and move with constant velocity: position(t) = position + velocity * t.

struct Box {
  Eigen::Vector2d center_m{2.0, 0.0};      // [m] footprint centre (x, y)
  Eigen::Vector3d size_m{0.4, 0.4, 0.6};   // [m] extent along x, y, z
  double yaw_rad = 0.0;                    // [rad] about z
  Eigen::Vector2d velocity_mps{0.0, 0.0};  // [m/s]
};

struct Cylinder {
  Eigen::Vector2d center_m{2.0, 0.0};      // [m] axis position (x, y)
  double radius_m = 0.2;                   // [m]
  double height_m = 0.6;                   // [m]
  Eigen::Vector2d velocity_mps{0.0, 0.0};  // [m/s]
};

struct NoiseOptions {
  double disparity_sigma_px = 0.0;  // Gaussian noise added to valid disparities [px]
  double dropout_fraction = 0.0;    // fraction of valid pixels set to 0 (no match)
  double image_sigma = 0.0;         // Gaussian noise on the grey images [grey levels]
  std::uint64_t seed = 1;           // same seed, same frames
};

struct SceneOptions {
  geometry::StereoCamera camera;
  geometry::CameraMounting mounting;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  NoiseOptions noise;
  double max_range_m = 20.0;  // [m] surfaces deeper than this (along the optical
                              // axis) render as no match (0)
};

// What a pixel of a rendered frame sees.
enum Label : std::uint16_t {
  kLabelNone = 0,          // nothing within range (disparity 0)
  kLabelFloor = 1,         // the floor plane
  kLabelObstacleBase = 2,  // obstacle i has label kLabelObstacleBase + i
};

struct GroundTruthObstacle {
  int index = 0;                 // boxes first, then cylinders, in option order
  Eigen::Vector2d center_m;      // [m] footprint centre (x, y) at the frame time
  Eigen::Vector2d footprint_m;   // [m] axis-aligned footprint extent (x, y)
  double height_m = 0.0;         // [m]
  Eigen::Vector2d velocity_mps;  // [m/s]
};

struct Frame {
  double time_s = 0.0;
  cv::Mat disparity;  // CV_32FC1 [px], exact (plus configured noise); 0 = no match
  cv::Mat label;      // CV_16UC1, see Label (before noise and dropouts)
  cv::Mat left;       // CV_8UC1 textured left image
  cv::Mat right;      // CV_8UC1 textured right image, rectified to the left
  std::vector<GroundTruthObstacle> obstacles;
};

// Throws std::invalid_argument naming the first value a Scene cannot use
// (non-positive focal length, baseline, image size, sizes, radii; noise out of
// range; a camera at or below the floor).
void ValidateSceneOptions(const SceneOptions& options);

// Rotation taking vectors of the left optical frame (x right, y down,
// z forward) to base_link: Ry(pitch) * Rx(roll) * R0, where R0 maps the optical
// axes of an unrotated camera to base_link (z -> x, x -> -y, y -> -z). Roll is
// therefore a rotation about the optical axis: a rolled frame is the unrolled
// one rotated about the principal point. The same rotation the camera service
// publishes on rt/tf_static (geometry/frames.h).
using geometry::OpticalToBaseRotation;

// Optical centres in base_link [m]: the left one at (0, 0, height), the right
// one 'baseline' further along the left camera's optical x axis.
Eigen::Vector3d LeftCameraCentre(const geometry::CameraMounting& mounting);
Eigen::Vector3d RightCameraCentre(const geometry::StereoCamera& camera,
                                  const geometry::CameraMounting& mounting);

// Footprints of the obstacles at 'time_s', boxes first, then cylinders.
std::vector<GroundTruthObstacle> GroundTruthAt(const SceneOptions& options, double time_s);

// A static floor with obstacles seen by a stereo camera. Rendering is
// deterministic for given options and time: the noise of a frame is drawn
// from a generator seeded by (noise.seed, time_s), so frames do not depend on
// the order in which they are rendered.
//
// Each pixel (u, v) of the left camera casts the ray through its centre; the
// nearest of floor (z = 0), boxes and cylinders wins. Disparity is
// f * B / depth, depth measured along the optical axis. Hits deeper than
// max_range_m, and rays above the horizon, give disparity 0 and kLabelNone.
class Scene {
 public:
  // Throws std::invalid_argument for options ValidateSceneOptions refuses.
  explicit Scene(SceneOptions options);

  // Renders disparity, labels and ground truth at 'time_s'; the grey images
  // only when 'with_images' (they cost more).
  Frame Render(double time_s, bool with_images = false) const;

  // As Render, reusing the buffers already in 'frame' (no image allocation
  // when called again with the same frame). Without images, 'frame.left' and
  // 'frame.right' are released.
  void RenderInto(double time_s, bool with_images, Frame& frame) const;

  // Number of obstacles (boxes + cylinders); labels run up to
  // kLabelObstacleBase + obstacle_count() - 1.
  int obstacle_count() const;

  const SceneOptions& options() const { return options_; }

 private:
  SceneOptions options_;
  Eigen::Matrix3d optical_to_base_;
  Eigen::Vector3d left_centre_;
  Eigen::Vector3d right_centre_;
};

}  // namespace xhmap::scene

#endif  // XHMAP_SCENE_SCENE_H_
