#ifndef XHMAP_SCENE_SCENE_H_
#define XHMAP_SCENE_SCENE_H_

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "services/common/geometry/frames.h"
#include "services/common/geometry/stereo_camera.h"

namespace xhmap::scene {

// Positions and sizes are in base_link (REP-103: x forward, y left, z up),
// origin below the camera at the height of the flat floor (z = 0). Obstacles
// stand on the floor and move with constant velocity:
// position(t) = position + velocity * t.

// The floor's height along x, piecewise: from start_x_m on, the floor
// steps by step_m (a kerb face, vertical) and then rises with slope_rad
// (negative: down). Segments are sorted by start_x_m; before the first the
// floor is flat at z = 0.
struct FloorSegment {
  double start_x_m = 0.0;  // [m]
  double slope_rad = 0.0;  // [rad] rise along +x after start_x_m; |slope| < 80 deg
  double step_m = 0.0;     // [m] height change at start_x_m (kerb up > 0, down < 0)
};

struct GroundOptions {
  std::vector<FloorSegment> segments;  // empty: the flat floor
  // [rad] z grows by y * tan(cross_slope) (slope across the view); below 45 deg.
  double cross_slope_rad = 0.0;
  // [m] the floor ends here (a drop-off): no floor beyond; +inf: no end.
  double end_x_m = std::numeric_limits<double>::infinity();
};

// Height of the floor surface [m] at (x, y); NaN beyond end_x_m. At a step's
// start_x_m the height is the one after the step.
double FloorHeightAt(const GroundOptions& ground, double x, double y);

// Height [m] an obstacle centred on (x, y) stands on: FloorHeightAt, and
// beyond end_x_m the height the floor would have there had it gone on.
double BaseHeightAt(const GroundOptions& ground, double x, double y);

// The camera rolls about its optical axis as
// roll(t) = mounting.roll_rad + amplitude_rad * sin(2 pi frequency_hz t + phase_rad).
struct RollMotion {
  double amplitude_rad = 0.0;  // [rad] 0 (static) to below 30 deg
  double frequency_hz = 0.0;   // [Hz] 0 to 50
  double phase_rad = 0.0;      // [rad]
};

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
  RollMotion roll_motion;  // on top of mounting.roll_rad
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  GroundOptions ground;
  NoiseOptions noise;
  double max_range_m = 20.0;  // [m] surfaces deeper than this (along the optical
                              // axis) render as no match (0)
};

// What a pixel of a rendered frame sees.
enum Label : std::uint16_t {
  kLabelNone = 0,          // nothing within range (disparity 0)
  kLabelFloor = 1,         // the floor: its flat parts, ramps, and the vertical
                           // faces of its steps (a kerb face is floor, not an obstacle)
  kLabelObstacleBase = 2,  // obstacle i has label kLabelObstacleBase + i
};

struct GroundTruthObstacle {
  int index = 0;                 // boxes first, then cylinders, in option order
  Eigen::Vector2d center_m;      // [m] footprint centre (x, y) at the frame time
  Eigen::Vector2d footprint_m;   // [m] axis-aligned footprint extent (x, y)
  double height_m = 0.0;         // [m] from base to top
  double base_z_m = 0.0;         // [m] base height: BaseHeightAt(center_m)
  Eigen::Vector2d velocity_mps;  // [m/s]
};

struct Frame {
  double time_s = 0.0;
  double roll_rad = 0.0;  // [rad] the camera's roll at time_s (Scene::RollAt)
  cv::Mat disparity;      // CV_32FC1 [px], exact (plus configured noise); 0 = no match
  cv::Mat label;          // CV_16UC1, see Label (before noise and dropouts)
  cv::Mat left;           // CV_8UC1 textured left image
  cv::Mat right;          // CV_8UC1 textured right image, rectified to the left
  std::vector<GroundTruthObstacle> obstacles;
};

// Throws std::invalid_argument naming the first value a Scene cannot use
// (non-positive focal length, baseline, image size, sizes, radii; noise out of
// range; a camera at or below the floor at any roll it takes; unsorted floor
// segments, |slope| >= 80 deg, |cross slope| >= 45 deg, end_x_m <= 0; roll
// amplitude outside [0, 30 deg), frequency outside [0, 50] Hz; non-finite
// values, except end_x_m = +inf).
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

// Footprints and bases of the obstacles at 'time_s', boxes first, then
// cylinders.
std::vector<GroundTruthObstacle> GroundTruthAt(const SceneOptions& options, double time_s);

// A static floor with obstacles seen by a stereo camera. Rendering is
// deterministic for given options and time: the noise of a frame is drawn
// from a generator seeded by (noise.seed, time_s), so frames do not depend on
// the order in which they are rendered.
//
// Each pixel (u, v) of the left camera casts the ray through its centre; the
// nearest hit in front of the camera of the floor (its planes and step
// faces, see GroundOptions), boxes and cylinders wins. Disparity is
// f * B / depth, depth measured along the optical axis. Hits deeper than
// max_range_m, rays above the horizon and rays that fall past end_x_m give
// disparity 0 and kLabelNone.
class Scene {
 public:
  // Throws std::invalid_argument for options ValidateSceneOptions refuses.
  explicit Scene(SceneOptions options);

  // Renders disparity, labels and ground truth at 'time_s', with the camera
  // rolled by RollAt(time_s); the grey images only when 'with_images' (they
  // cost more).
  Frame Render(double time_s, bool with_images = false) const;

  // As Render, reusing the buffers already in 'frame' (no image allocation
  // when called again with the same frame). Without images, 'frame.left' and
  // 'frame.right' are released.
  void RenderInto(double time_s, bool with_images, Frame& frame) const;

  // Number of obstacles (boxes + cylinders); labels run up to
  // kLabelObstacleBase + obstacle_count() - 1.
  int obstacle_count() const;

  // The camera's roll [rad] at 'time_s': mounting.roll_rad plus roll_motion.
  double RollAt(double time_s) const;

  const SceneOptions& options() const { return options_; }

 private:
  // Where the cameras are and how they are turned at one time.
  struct CameraPose {
    Eigen::Matrix3d optical_to_base;
    Eigen::Vector3d left_centre;
    Eigen::Vector3d right_centre;
  };

  CameraPose PoseAt(double time_s) const;

  SceneOptions options_;
  CameraPose static_pose_;  // the pose at every time when the camera does not roll
};

}  // namespace xhmap::scene

#endif  // XHMAP_SCENE_SCENE_H_
